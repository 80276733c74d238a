// Evaluation of the segmentation (issue #15) on composite parts with ground-truth pieces, as
// meshes and as noisy clouds, side by side with CGAL's Shape Detection (Efficient RANSAC and
// region growing) on the same clouds.
//
//   reuleaux_evaluate_patches [--trials N] [--seed S] [--noise F] [--points N] [--no-peers] [--json OUT]
//
// Scores, per part: area-weighted recall (the share of the area of pieces above 3 % that lies in
// the patch covering most of its piece, when that patch has the piece's class), spurious patches
// (found patches above 0.5 % of the area that cover no piece's majority), and for recalled pieces
// the axis angle, offset, pitch and radius errors against the truth.
#include "../peers/peers.hpp"

#include <reuleaux/geometry/mesh.hpp>
#include <reuleaux/io/formats.hpp>
#include <reuleaux/pipeline/part.hpp>
#include <reuleaux/pipeline/pipeline.hpp>
#include <reuleaux/report/format.hpp>
#include <reuleaux/io/write.hpp>
#include <reuleaux/shapes/cad_solids.hpp>
#include <reuleaux/shapes/shapes.hpp>

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <array>
#include <map>
#include <random>
#include <unistd.h>

using namespace reuleaux;
namespace fs = std::filesystem;

namespace {

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

SE3<double> random_motion(std::mt19937_64& rng) {
  std::normal_distribution<double> N(0, 1);
  Eigen::Quaterniond q(N(rng), N(rng), N(rng), N(rng));
  q.normalize();
  return SE3<double>(q.toRotationMatrix(), Eigen::Vector3d(N(rng), N(rng), N(rng)) * 30);
}

/// Whether a recalled piece must also have its parameters right (the CAD evaluation).
bool strict_parameters = false;

struct Score {
  double recall = 0;
  int spurious = 0, pieces = 0, recalled = 0;
  double worst_axis_deg = 0, worst_offset = 0, worst_pitch = 0, worst_radius = 0;
  std::vector<std::pair<std::string, std::string>> confusions;  // truth class → found class of missed pieces
  std::vector<std::string> misses;                              // each missed piece, its area share and what was found
};

/// Whether to print each missed piece (--misses).
bool print_misses = false;

/// `truth[e]` is the piece of element e, `found[e]` its patch; `area[e]` its area; `found_class[p]`
/// the class of patch p and `symmetry(p)` its parameters.
template <class SymmetryOf>
Score score(const shapes::Composite& c, const std::vector<int>& truth, const std::vector<int>& found, const std::vector<double>& area,
            const std::vector<LowerPair>& found_class, SymmetryOf symmetry) {
  Score s;
  const std::size_t P = c.pieces.size(), F = found_class.size();
  std::vector<std::vector<double>> overlap(P, std::vector<double>(F + 1, 0.0));
  std::vector<double> piece_area(P, 0.0), found_area(F, 0.0);
  double total = 0;
  for (std::size_t e = 0; e < truth.size(); ++e) {
    total += area[e];
    piece_area[std::size_t(truth[e])] += area[e];
    const std::size_t f = found[e] >= 0 ? std::size_t(found[e]) : F;
    overlap[std::size_t(truth[e])][f] += area[e];
    if (f < F) found_area[f] += area[e];
  }
  std::vector<bool> matched(F, false);
  double considered = 0, hit = 0;
  for (std::size_t p = 0; p < P; ++p) {
    std::size_t best = F;
    for (std::size_t f = 0; f < F; ++f)
      if (best == F || overlap[p][f] > overlap[p][best]) best = f;
    if (best < F) matched[best] = true;  // a patch holding most of any piece is not spurious
    if (piece_area[p] < 0.03 * total || c.pieces[p].truth.pair == LowerPair::insufficient) continue;  // small, or of unknown truth
    ++s.pieces;
    considered += piece_area[p];
    const LowerPair want = c.pieces[p].truth.pair;
    auto miss = [&](const std::string& found, const std::string& why) {
      s.confusions.emplace_back(to_string(want), found);
      char line[256];
      std::snprintf(line, sizeof line, "piece %zu (%.1f %% of the area, %s): %s, its patch holds %.0f %% of it%s", p, 100 * piece_area[p] / total,
                    to_string(want), found.c_str(), best < F ? 100 * overlap[p][best] / piece_area[p] : 0.0, why.c_str());
      s.misses.push_back(line);
    };
    if (best == F) {
      miss("no patch", "");
      continue;
    }
    if (found_class[best] != want) {
      miss(to_string(found_class[best]), "");
      continue;
    }
    const shapes::Errors e = shapes::compare(c.pieces[p].truth, symmetry(best));
    // With the parameters required (CAD truth), a piece counts only when its patch has its
    // surface within issue #35's goals: axis or normal 0.5°, offset and radius 0.5 %.
    if (strict_parameters && (e.axis_deg > 0.5 || e.offset > 0.005 || e.radius > 0.005)) {
      char why[128];
      std::snprintf(why, sizeof why, " (axis %.2f°, offset %.4f, radius %.2f %%)", e.axis_deg, e.offset, 100 * e.radius);
      miss(std::string(to_string(found_class[best])) + " (parameters off)", why);
      continue;
    }
    ++s.recalled;
    hit += overlap[p][best];
    s.worst_axis_deg = std::max(s.worst_axis_deg, e.axis_deg);
    s.worst_offset = std::max(s.worst_offset, e.offset);
    s.worst_pitch = std::max(s.worst_pitch, e.pitch);
    s.worst_radius = std::max(s.worst_radius, e.radius);
  }
  for (std::size_t f = 0; f < F; ++f)
    if (!matched[f] && found_area[f] >= 0.005 * total) ++s.spurious;
  s.recall = considered > 0 ? hit / considered : 1;
  return s;
}

/// Points drawn by area with the piece of each, and σ of Gaussian noise.
SurfaceSamples sample_pieces(const shapes::Composite& c, std::size_t n, double sigma, std::mt19937_64& rng, std::vector<int>& piece) {
  shapes::Shape whole;
  whole.mesh = c.mesh;
  std::vector<Eigen::Index> faces;
  SurfaceSamples s = shapes::sample(whole, n, sigma, rng, &faces);
  piece.clear();
  for (Eigen::Index f : faces) piece.push_back(c.face_piece[std::size_t(f)]);
  return s;
}

/// A peer's shape refitted by least squares to the points it was given (plane: PCA; sphere: the
/// algebraic fit |p|² = 2 c·p + k; cylinder: the axis of least normal scatter, then a circle fit
/// across it), so that the strict CAD score measures the peer's segmentation, not its fitter.
peers::Primitive refitted(peers::Primitive p, const SurfaceSamples& cloud, const std::vector<int>& labels, int id) {
  std::vector<Eigen::Index> mine;
  for (std::size_t i = 0; i < labels.size(); ++i)
    if (labels[i] == id) mine.push_back(Eigen::Index(i));
  if (mine.size() < 6) return p;
  const Eigen::Index n = Eigen::Index(mine.size());
  Eigen::Matrix3Xd P(3, n), N(3, n);
  for (Eigen::Index k = 0; k < n; ++k) P.col(k) = cloud.points.col(mine[std::size_t(k)]), N.col(k) = cloud.normals.col(mine[std::size_t(k)]);
  const Eigen::Vector3d c = P.rowwise().mean();
  const Eigen::Matrix3Xd Q = P.colwise() - c;
  if (p.type == "plane") {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(Q * Q.transpose());
    p.axis = es.eigenvectors().col(0), p.point = c;
  } else if (p.type == "sphere") {
    Eigen::MatrixXd A(n, 4);
    Eigen::VectorXd b(n);
    for (Eigen::Index k = 0; k < n; ++k) A.row(k) << 2 * Q.col(k).transpose(), 1, b(k) = Q.col(k).squaredNorm();
    const Eigen::Vector4d x = A.colPivHouseholderQr().solve(b);
    p.point = c + x.head<3>(), p.radius = std::sqrt(std::max(0.0, x(3) + x.head<3>().squaredNorm()));
  } else if (p.type == "cylinder") {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(N * N.transpose());
    const Eigen::Vector3d a = es.eigenvectors().col(0), u = a.unitOrthogonal(), v = a.cross(u);
    Eigen::MatrixXd A(n, 3);
    Eigen::VectorXd b(n);
    for (Eigen::Index k = 0; k < n; ++k) {
      const double x = Q.col(k).dot(u), y = Q.col(k).dot(v);
      A.row(k) << 2 * x, 2 * y, 1, b(k) = x * x + y * y;
    }
    const Eigen::Vector3d x = A.colPivHouseholderQr().solve(b);
    p.axis = a, p.point = c + x(0) * u + x(1) * v, p.radius = std::sqrt(std::max(0.0, x(2) + x(0) * x(0) + x(1) * x(1)));
  }
  return p;
}

/// A peer's shapes as a segmentation: each point labelled with the shape it was assigned to.
Score score_peer(const shapes::Composite& c, const std::vector<int>& truth, const std::vector<double>& area, std::vector<peers::Primitive> shapes,
                 const std::vector<int>& labels, const SurfaceSamples& cloud) {
  if (strict_parameters)
    for (std::size_t k = 0; k < shapes.size(); ++k) shapes[k] = refitted(shapes[k], cloud, labels, int(k));
  std::vector<LowerPair> cls;
  for (const auto& p : shapes)
    cls.push_back(p.type == "plane"                       ? LowerPair::planar
                  : p.type == "sphere"                    ? LowerPair::spherical
                  : p.type == "cylinder"                  ? LowerPair::cylindrical
                  : p.type == "cone" || p.type == "torus" ? LowerPair::revolute
                                                          : LowerPair::none);
  return score(c, truth, labels, area, cls, [&](std::size_t f) {
    Symmetry s;
    const peers::Primitive& p = shapes[f];
    s.pair = cls[f];
    s.axis_direction = p.axis, s.axis_point = p.point, s.radius = p.radius;
    s.normal = p.axis, s.point = p.point, s.center = p.point;
    return s;
  });
}

struct Tally {
  double recall = 0;
  int spurious = 0, parts = 0, pieces = 0, recalled = 0;
  double axis = 0, offset = 0, pitch = 0, radius = 0, ms = 0, whole_ms = 0;
  double normals_ms = 0;  // clouds: estimating the normals, which both the whole-part analysis and the patches need
  std::map<std::string, int> confusion;
  void add(const Score& s, double t_ms, double whole) {
    recall += s.recall, spurious += s.spurious, ++parts, pieces += s.pieces, recalled += s.recalled;
    axis = std::max(axis, s.worst_axis_deg), offset = std::max(offset, s.worst_offset);
    pitch = std::max(pitch, s.worst_pitch), radius = std::max(radius, s.worst_radius);
    ms += t_ms, whole_ms += whole;
    for (const auto& [a, b] : s.confusions) ++confusion[a + " → " + b];
  }
  nlohmann::json json() const {
    nlohmann::json j = {{"parts", parts},
                        {"recall", parts ? recall / parts : 0},
                        {"spurious_per_part", parts ? double(spurious) / parts : 0},
                        {"pieces", pieces},
                        {"pieces_recalled", recalled},
                        {"worst_axis_deg", axis},
                        {"worst_offset", offset},
                        {"worst_pitch", pitch},
                        {"worst_radius", radius},
                        {"mean_ms", parts ? ms / parts : 0},
                        {"mean_whole_part_ms", parts ? whole_ms / parts : 0},
                        {"mean_normals_ms", parts ? normals_ms / parts : 0}};
    j["confusion"] = confusion;
    return j;
  }
  void print(const std::string& what) const {
    std::printf("%-32s recall %5.1f %%  spurious/part %.2f  pieces %d/%d  axis ≤ %.2f°  offset ≤ %.3f  pitch ≤ %.2f %%  radius ≤ %.2f %%  %7.1f ms",
                what.c_str(), parts ? 100 * recall / parts : 0.0, parts ? double(spurious) / parts : 0.0, recalled, pieces, axis, offset, 100 * pitch,
                100 * radius, parts ? ms / parts : 0.0);
    if (whole_ms > 0) std::printf(" (%.2f× the whole-part analysis", ms / whole_ms);
    if (whole_ms > 0 && normals_ms > 0) std::printf("; %.2f× it with the normals' estimation", ms / (whole_ms + normals_ms));
    if (whole_ms > 0) std::printf(")");
    std::printf("\n");
    for (const auto& [k, n] : confusion) std::printf("    missed: %s ×%d\n", k.c_str(), n);
  }
};

/// The faces of a box seen by a depth camera, as the evaluation's truth: sequential RANSAC on the
/// positions alone (the segmenter's normals play no part), planes within `threshold` of at least a
/// tenth of the points each, up to the three faces a camera can see, every two at least 30° apart;
/// each point then on the nearest face within the threshold (−1: on none). `normals` gets the
/// faces' unit normals. Seeded, so every run draws the same.
std::vector<int> box_faces(const Eigen::Matrix3Xd& p, double threshold, std::vector<Eigen::Vector3d>& normals) {
  const Eigen::Index n = p.cols();
  std::vector<int> face(static_cast<std::size_t>(n), -1);
  std::vector<Eigen::Vector3d> centroid;
  normals.clear();
  std::mt19937_64 rng(39);
  std::uniform_int_distribution<Eigen::Index> any(0, std::max<Eigen::Index>(0, n - 1));
  std::vector<bool> taken(static_cast<std::size_t>(n), false);
  const auto distance = [&](Eigen::Index i, const Eigen::Vector3d& c, const Eigen::Vector3d& nn) { return std::abs((p.col(i) - c).dot(nn)); };
  for (int f = 0; f < 3 && n >= 30; ++f) {
    Eigen::Vector3d best_c = Eigen::Vector3d::Zero(), best_n = Eigen::Vector3d::Zero();
    Eigen::Index best = 0;
    for (int it = 0; it < 2000; ++it) {
      const Eigen::Index a = any(rng), b = any(rng), c = any(rng);
      if (taken[std::size_t(a)] || taken[std::size_t(b)] || taken[std::size_t(c)]) continue;
      const Eigen::Vector3d nn = (p.col(b) - p.col(a)).cross(p.col(c) - p.col(a));
      if (!(nn.norm() > 0)) continue;
      Eigen::Index count = 0;
      for (Eigen::Index i = 0; i < n; ++i) count += !taken[std::size_t(i)] && distance(i, p.col(a), nn.normalized()) <= threshold;
      if (count > best) best = count, best_c = p.col(a), best_n = nn.normalized();
    }
    if (best < n / 10) break;
    // Least squares on the inliers, twice.
    for (int pass = 0; pass < 2; ++pass) {
      Eigen::Vector3d c = Eigen::Vector3d::Zero();
      std::vector<Eigen::Index> in;
      for (Eigen::Index i = 0; i < n; ++i)
        if (!taken[std::size_t(i)] && distance(i, best_c, best_n) <= threshold) in.push_back(i), c += p.col(i);
      c /= double(in.size());
      Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
      for (Eigen::Index i : in) M += (p.col(i) - c) * (p.col(i) - c).transpose();
      best_c = c, best_n = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(M).eigenvectors().col(0);
    }
    bool apart = true;
    for (const Eigen::Vector3d& m : normals) apart = apart && std::abs(m.dot(best_n)) <= std::cos(M_PI / 6);
    if (!apart) break;
    normals.push_back(best_n), centroid.push_back(best_c);
    for (Eigen::Index i = 0; i < n; ++i)
      if (distance(i, best_c, best_n) <= threshold) taken[std::size_t(i)] = true;
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    double nearest = threshold;
    for (std::size_t f = 0; f < normals.size(); ++f)
      if (const double d = distance(i, centroid[f], normals[f]); d <= nearest) nearest = d, face[std::size_t(i)] = int(f);
  }
  return face;
}

/// What each mOSD object is, by inspection of the labelled depth images (report.md).
std::string mosd_kind(const std::string& scene, int object) {
  if (object == 0) return "table";
  if (scene == "learn0" || scene == "learn25") return "box";
  if (scene == "learn34") return object == 1 ? "can lying, end on" : "pot";
  if (scene == "learn40") return object == 1 ? "pot" : object == 2 ? "small can" : "mug";
  return "object";
}

/// One real Kinect scene of mOSD: the patches of the table (labels 1–9) and of each object
/// (labels 10 k … 10 k + 9), and for the objects' largest patches the angle of their axis or
/// normal to the table's normal.
nlohmann::json evaluate_scene(const fs::path& file, const PatchOptions& po, const std::string& dump) {
  std::ifstream in(file, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), {});
  io::LoadLimits limits;
  const io::RawGeometry raw = io::read_pcd(bytes, limits);
  std::vector<Eigen::Index> keep;
  for (Eigen::Index i = 0; i < raw.vertices.cols(); ++i)
    if (raw.vertices.col(i).allFinite() && raw.labels.size() == raw.vertices.cols() && raw.labels(i) > 0) keep.push_back(i);
  Eigen::Matrix3Xd points(3, Eigen::Index(keep.size()));
  std::vector<int> object(keep.size());
  for (std::size_t k = 0; k < keep.size(); ++k) {
    points.col(Eigen::Index(k)) = raw.vertices.col(keep[k]);
    const int l = int(raw.labels(keep[k]));
    object[k] = l < 10 ? 0 : l / 10 - 1;  // 0: the table, 1…: the objects
  }
  pipeline::Part cloud;
  cloud.kind = pipeline::PartKind::points;
  const auto t0 = std::chrono::steady_clock::now();
  spatial::NormalOptions estimation;
  estimation.viewpoint = raw.viewpoint.value_or(Eigen::Vector3d::Zero());  // the camera at the origin (the README)
  cloud.samples = spatial::estimate_normals(points, estimation);
  const double normals_ms = ms_since(t0);
  nlohmann::json j = {{"file", file.filename().string()}, {"points", keep.size()}};
  if (cloud.samples.size() != keep.size()) {
    j["error"] = "normal estimation dropped points";
    return j;
  }
  double seg_ms = 0;
  PatchOptions scene_po = po;
  scene_po.classify = for_samples(po.classify, cloud.samples);
  const Segmentation s = pipeline::segment_part(cloud, scene_po, 40, &seg_ms);
  j["normals_ms"] = normals_ms, j["segment_ms"] = seg_ms, j["patches"] = s.patches.size();
  j["position_noise"] = cloud.samples.position_noise, j["normal_error_over_model"] = cloud.samples.structured_noise;
  if (!dump.empty()) {
    // Every point as "x y z nx ny nz object patch surface index" (the patch's surface type by name,
    // the point's index in the file, its area weight).
    fs::create_directories(dump);
    std::ofstream out(fs::path(dump) / (file.stem().string() + ".points.txt"));
    std::ofstream(fs::path(dump) / (file.stem().string() + ".faces.txt"));  // box faces are appended below
    for (std::size_t k = 0; k < keep.size(); ++k) {
      const Eigen::Vector3d x = cloud.samples.points.col(Eigen::Index(k)), n = cloud.samples.normals.col(Eigen::Index(k));
      const int l = s.labels[k];
      out << x(0) << ' ' << x(1) << ' ' << x(2) << ' ' << n(0) << ' ' << n(1) << ' ' << n(2) << ' ' << object[k] << ' ' << l << ' '
          << (l >= 0 ? to_string(s.patches[std::size_t(l)].surface) : "-") << ' ' << keep[k] << ' ' << cloud.samples.areas(Eigen::Index(k)) << '\n';
    }
  }
  const int objects = *std::max_element(object.begin(), object.end()) + 1;
  // Per object: the share of its points in each patch.
  std::vector<std::map<int, double>> share(static_cast<std::size_t>(objects));
  std::vector<double> count(static_cast<std::size_t>(objects), 0.0);
  for (std::size_t k = 0; k < keep.size(); ++k) ++count[std::size_t(object[k])], share[std::size_t(object[k])][s.labels[k]] += 1;
  Eigen::Vector3d table_normal = Eigen::Vector3d::Zero();
  // Degrees between a line (an axis or a normal, either sign) and the table's normal.
  const auto to_table = [&](const Eigen::Vector3d& d) { return std::acos(std::min(1.0, std::abs(d.normalized().dot(table_normal)))) * 180 / M_PI; };
  nlohmann::json objs = nlohmann::json::array();
  std::vector<std::vector<Eigen::Index>> members(static_cast<std::size_t>(objects));
  for (std::size_t k = 0; k < keep.size(); ++k) members[std::size_t(object[k])].push_back(Eigen::Index(k));
  for (int o = 0; o < objects; ++o) {
    const auto& mine = members[std::size_t(o)];
    Eigen::Matrix3Xd object_points(3, Eigen::Index(mine.size()));  // the object's points, as labelled
    for (std::size_t k = 0; k < mine.size(); ++k) object_points.col(Eigen::Index(k)) = points.col(mine[k]);
    nlohmann::json parts = nlohmann::json::array();
    std::vector<std::pair<double, int>> order;
    for (const auto& [patch, n] : share[std::size_t(o)]) order.push_back({n / count[std::size_t(o)], patch});
    std::sort(order.rbegin(), order.rend());
    for (const auto& [frac, patch] : order) {
      if (frac < 0.15 || patch < 0) continue;
      const Patch& p = s.patches[std::size_t(patch)];
      nlohmann::json e = {{"patch", patch}, {"share", frac}, {"class", to_string(p.symmetry.pair)}, {"surface", to_string(p.surface)}};
      const Eigen::Vector3d dir = p.symmetry.pair == LowerPair::planar ? p.symmetry.normal : p.symmetry.axis_direction;
      if (o == 0 && parts.empty() && p.symmetry.pair == LowerPair::planar) table_normal = p.symmetry.normal.normalized();
      if (o > 0 && table_normal.norm() > 0 && dir.norm() > 0) e["angle_to_table_normal_deg"] = to_table(dir);
      parts.push_back(e);
    }
    // A box's faces (the truth: box_faces, on the positions): the share of each face's area in
    // plane patches whose normal is within 10° of the face's.
    nlohmann::json faces = nlohmann::json::array();
    if (mosd_kind(file.stem().string(), o) == "box") {
      std::vector<Eigen::Vector3d> normal;
      const std::vector<int> face = box_faces(object_points, 3 * cloud.samples.position_noise, normal);
      for (std::size_t f = 0; f < normal.size(); ++f) {
        double area = 0, planar = 0;
        std::size_t points = 0;
        for (std::size_t k = 0; k < mine.size(); ++k) {
          if (face[k] != int(f)) continue;
          const double a = cloud.samples.areas(mine[k]);
          area += a, ++points;
          const int l = s.labels[std::size_t(mine[k])];
          if (l >= 0 && s.patches[std::size_t(l)].surface == SurfaceType::plane &&
              std::abs(s.patches[std::size_t(l)].symmetry.normal.normalized().dot(normal[f])) >= std::cos(10 * M_PI / 180))
            planar += a;
        }
        nlohmann::json fj = {{"face", f},
                             {"points", points},
                             {"share_of_object", double(points) / count[std::size_t(o)]},
                             {"planar_share", area > 0 ? planar / area : 0}};
        if (table_normal.norm() > 0) fj["angle_to_table_normal_deg"] = to_table(normal[f]);
        faces.push_back(fj);
        if (!dump.empty()) {
          std::ofstream out(fs::path(dump) / (file.stem().string() + ".faces.txt"), std::ios::app);  // "index-in-scene object face"
          for (std::size_t k = 0; k < mine.size(); ++k)
            if (face[k] == int(f)) out << keep[std::size_t(mine[k])] << ' ' << o << ' ' << f << '\n';
        }
      }
    }
    // The whole object as a user would cut it out of the scene: its points alone, a depth camera's
    // at the origin, through the pipeline at default options (its class, and its axis, normal or
    // direction to the table's normal).
    nlohmann::json whole;
    if (o > 0) {
      pipeline::PartOptions cut;
      cut.sensor = pipeline::Sensor::depth_camera;
      cut.estimation.viewpoint = estimation.viewpoint;
      const pipeline::Result r = pipeline::run_pipeline(pipeline::cloud_part(object_points, {}, cut), pipeline::PipelineOptions{});
      if (r.analysis) {
        const Symmetry& sym = r.analysis->symmetry();
        whole["class"] = to_string(sym.pair);
        const Eigen::Vector3d d = sym.pair == LowerPair::planar ? sym.normal : sym.pair == LowerPair::prismatic ? sym.direction : sym.axis_direction;
        if (table_normal.norm() > 0 && d.norm() > 0) whole["angle_to_table_normal_deg"] = to_table(d);
      } else
        whole["error"] = r.error;
    }
    // The peer on the same points and normals: PCL's plane and cylinder models, the one with more inliers.
    const peers::Primitive pcl = peers::pcl_sac(cloud.samples.select(mine), {"plane", "cylinder"});
    nlohmann::json peer = {{"type", pcl.type}, {"inlier_share", pcl.inlier_share}, {"radius", pcl.radius}, {"ms", pcl.ms}};
    if (o > 0 && table_normal.norm() > 0 && pcl.axis.norm() > 0) peer["angle_to_table_normal_deg"] = to_table(pcl.axis);
    objs.push_back({{"object", o == 0 ? "table" : "object " + std::to_string(o)},
                    {"kind", mosd_kind(file.stem().string(), o)},
                    {"points", count[std::size_t(o)]},
                    {"patches", parts},
                    {"pcl_sac", peer},
                    {"box_faces", faces},
                    {"whole", whole}});
  }
  j["objects"] = objs;
  return j;
}

/// A CAD part as a composite: OpenCASCADE's tessellation at `relative_deflection` of its diagonal,
/// every B-rep face a piece with the truth of its own surface (free-form faces: truth unknown,
/// not scored).
/// The piece of each face of `loaded`, the composite's mesh after the loader (which welds close
/// vertices, drops the faces that leaves degenerate and re-indexes): the piece of the composite's
/// face whose centroid is nearest, within a thousandth of the diagonal. Empty when some loaded face
/// has none.
std::vector<int> loaded_face_pieces(const shapes::Composite& c, const TriangleMesh& loaded) {
  if (loaded.faces.cols() == Eigen::Index(c.face_piece.size())) return c.face_piece;
  auto centroid = [](const TriangleMesh& m, Eigen::Index f) -> Eigen::Vector3d {
    return (m.vertices.col(m.faces(0, f)) + m.vertices.col(m.faces(1, f)) + m.vertices.col(m.faces(2, f))) / 3;
  };
  const double cell = 1e-3 * c.size;
  auto cell_of = [&](const Eigen::Vector3d& x) {
    return std::array<long long, 3>{std::llround(std::floor(x(0) / cell)), std::llround(std::floor(x(1) / cell)),
                                    std::llround(std::floor(x(2) / cell))};
  };
  std::map<std::array<long long, 3>, std::vector<Eigen::Index>> grid;
  for (Eigen::Index f = 0; f < c.mesh.faces.cols(); ++f) grid[cell_of(centroid(c.mesh, f))].push_back(f);
  std::vector<int> out;
  for (Eigen::Index f = 0; f < loaded.faces.cols(); ++f) {
    const Eigen::Vector3d x = centroid(loaded, f);
    const auto k = cell_of(x);
    double best = cell;
    int piece = -1;
    for (long long i = -1; i <= 1; ++i)
      for (long long j = -1; j <= 1; ++j)
        for (long long l = -1; l <= 1; ++l) {
          const auto it = grid.find({k[0] + i, k[1] + j, k[2] + l});
          if (it == grid.end()) continue;
          for (Eigen::Index g : it->second)
            if (const double d = (centroid(c.mesh, g) - x).norm(); d < best) best = d, piece = c.face_piece[std::size_t(g)];
        }
    if (piece < 0) return {};
    out.push_back(piece);
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  int trials = 2;
  std::uint64_t seed = 7;
  double noise = 0.002;
  std::size_t points = 40000;
  bool with_peers = true;
  double tolerance = ClassifyOptions{}.tolerance;
  double min_patch_area = PatchOptions{}.min_area_fraction;
  std::string json_out, only, dump, mosd;
  bool cad = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&] { return i + 1 < argc ? std::string(argv[++i]) : std::string(); };
    if (a == "--trials")
      trials = std::stoi(next());
    else if (a == "--seed")
      seed = std::stoull(next());
    else if (a == "--noise")
      noise = std::stod(next());
    else if (a == "--points")
      points = std::stoul(next());
    else if (a == "--no-peers")
      with_peers = false;
    else if (a == "--json")
      json_out = next();
    else if (a == "--only")
      only = next();
    else if (a == "--dump")
      dump = next();
    else if (a == "--mosd")
      mosd = next();
    else if (a == "--tolerance")
      tolerance = std::stod(next());
    else if (a == "--min-patch-area")
      min_patch_area = std::stod(next());
    else if (a == "--cad")
      cad = true;
    else if (a == "--misses")
      print_misses = true;
    else {
      std::cerr << "usage: reuleaux_evaluate_patches [--trials N] [--seed S] [--noise F] [--points N] [--no-peers] [--only NAME] [--json OUT] "
                   "[--cad] [--misses] [--dump DIR] [--mosd DIR] [--tolerance T] [--min-patch-area F]\n";
      return 2;
    }
  }
  if (!mosd.empty()) {
    nlohmann::json scenes = nlohmann::json::array();
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(mosd))
      if (e.path().extension() == ".pcd") files.push_back(e.path());
    std::sort(files.begin(), files.end());
    for (const auto& f : files) {
      PatchOptions po_scene;
      po_scene.classify.tolerance = tolerance;
      po_scene.min_area_fraction = min_patch_area;
      scenes.push_back(evaluate_scene(f, po_scene, dump));
    }
    // One row per object: our patches over 15 % of it (class, share, axis or normal to the
    // table's normal), and PCL's answer on the same points.
    std::printf(
        "| scene | object | kind | points | reuleaux patches | PCL SAC (plane, cylinder) | the object cut out, whole "
        "|\n|---|---|---|---|---|---|---|\n");
    for (const auto& sc : scenes)
      for (const auto& ob : sc["objects"]) {
        std::string ours;
        for (const auto& p : ob["patches"]) {
          char b[160];
          std::snprintf(b, sizeof b, "%s%s %.0f %%", ours.empty() ? "" : " + ", p["surface"].get<std::string>().c_str(),
                        100 * p["share"].get<double>());
          ours += b;
          if (p.contains("angle_to_table_normal_deg")) ours += " (" + report::fmt("%.1f", p["angle_to_table_normal_deg"].get<double>()) + "°)";
        }
        const auto& q = ob["pcl_sac"];
        std::string peer = q["type"].get<std::string>() + " " + report::fmt("%.1f", 100 * q["inlier_share"].get<double>()) + " %";
        if (q.contains("angle_to_table_normal_deg")) peer += " (" + report::fmt("%.1f", q["angle_to_table_normal_deg"].get<double>()) + "°)";
        std::string whole;
        if (ob["whole"].contains("class")) {
          whole = ob["whole"]["class"].get<std::string>();
          if (ob["whole"].contains("angle_to_table_normal_deg"))
            whole += " (" + report::fmt("%.1f", ob["whole"]["angle_to_table_normal_deg"].get<double>()) + "°)";
        }
        std::printf("| %s | %s | %s | %.0f | %s | %s | %s |\n", sc["file"].get<std::string>().c_str(), ob["object"].get<std::string>().c_str(),
                    ob["kind"].get<std::string>().c_str(), ob["points"].get<double>(), ours.c_str(), peer.c_str(), whole.c_str());
      }
    // One row per box face: its share of the box, its normal to the table's, and the share of its
    // area in our plane patches of its normal (within 10°). Goal of #39: 80 %.
    std::printf(
        "\n| scene | object | face | share of the object | face normal to the table's normal | area in plane patches of its normal |\n"
        "|---|---|---|---|---|---|\n");
    for (const auto& sc : scenes)
      for (const auto& ob : sc["objects"])
        for (const auto& f : ob["box_faces"])
          std::printf("| %s | %s | %d | %.0f %% | %.1f° | %.0f %% |\n", sc["file"].get<std::string>().c_str(),
                      ob["object"].get<std::string>().c_str(), f["face"].get<int>(), 100 * f["share_of_object"].get<double>(),
                      f.value("angle_to_table_normal_deg", 0.0), 100 * f["planar_share"].get<double>());
    if (!json_out.empty()) std::ofstream(json_out) << scenes.dump(1) << "\n";
    return 0;
  }
  std::mt19937_64 rng(seed);
  const fs::path dir = fs::temp_directory_path() / ("reuleaux_patches_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  Tally mesh_all, cloud_all, ransac_all, growing_all;
  nlohmann::json per_part = nlohmann::json::array();
  PatchOptions po;
  // The parts: generated composites at random poses and scales, or (--cad) CAD parts with the truth
  // of their B-rep faces, OpenCASCADE-made and MFCAD's, meshed at a coarse and a fine deflection.
  std::vector<std::pair<std::string, std::function<shapes::Composite(int)>>> parts;
  if (cad) {
    strict_parameters = true;
    std::vector<std::pair<std::string, std::string>> steps;
    for (const std::string name : {"bracket", "stepped_shaft", "filleted_block", "chamfered_block", "cylinder", "cone", "revolved_spline", "torus"}) {
      const std::string step = (dir / (name + std::string(".step"))).string();
      shapes::cad::write(name, step);
      steps.emplace_back(name, step);
    }
    const std::string mfcad = std::string(REULEAUX_SOURCE_DIR) + "/tests/data/third_party/mfcad/";
    for (const auto& e : fs::directory_iterator(mfcad))
      if (e.path().extension() == ".step") steps.emplace_back("mfcad " + e.path().stem().string(), e.path().string());
    std::sort(steps.begin() + 8, steps.end());
    for (const auto& [name, step] : steps)
      for (const double d : {0.01, 0.001})
        parts.emplace_back(name + (d > 0.005 ? " coarse" : " fine"),
                           [=, name = name, step = step](int) { return shapes::cad::tessellated(step, d, name); });
    trials = 1;
  } else {
    for (const std::string& name : shapes::composite_names())
      parts.emplace_back(name, [&, name](int) {
        const double scale = std::exp(std::uniform_real_distribution<double>(std::log(0.5), std::log(20))(rng));
        return shapes::place(shapes::make_composite(name), random_motion(rng), scale);
      });
  }
  for (const auto& [name, make] : parts) {
    if (!only.empty() && name.find(only) == std::string::npos) continue;
    for (int t = 0; t < trials; ++t) {
      const shapes::Composite c = make(t);
      // As a mesh, through a file and the loader (welding, repair, crease normals).
      std::string file_name = name + ".obj";
      std::replace(file_name.begin(), file_name.end(), ' ', '_');
      const fs::path file = dir / file_name;
      io::write_obj(file.string(), c.mesh);
      const pipeline::Part part = pipeline::load_part(file.string());
      double whole_ms = 0, seg_ms = 0;
      pipeline::analyze_part(part, {}, &whole_ms);
      const Segmentation seg = pipeline::segment_part(part, po, 40, &seg_ms);
      std::vector<double> area(part.mesh.faces.cols());
      for (Eigen::Index f = 0; f < part.mesh.faces.cols(); ++f) {
        const auto a = part.mesh.vertices.col(part.mesh.faces(0, f)), b = part.mesh.vertices.col(part.mesh.faces(1, f)),
                   cc = part.mesh.vertices.col(part.mesh.faces(2, f));
        area[std::size_t(f)] = 0.5 * (b - a).cross(cc - a).norm();
      }
      std::vector<LowerPair> cls;
      for (const Patch& p : seg.patches) cls.push_back(p.symmetry.pair);
      const std::vector<int> face_truth = loaded_face_pieces(c, part.mesh);
      if (face_truth.empty()) {
        std::printf("%s: the loader changed faces beyond dropping some (%ld → %ld); skipped\n", name.c_str(), long(c.face_piece.size()),
                    long(part.mesh.faces.cols()));
        continue;
      }
      const Score ms = score(c, face_truth, seg.labels, area, cls, [&](std::size_t f) { return seg.patches[f].symmetry; });
      mesh_all.add(ms, seg_ms, whole_ms);
      // As a noisy cloud without normals.
      std::vector<int> truth;
      const SurfaceSamples raw = sample_pieces(c, points, noise * c.size, rng, truth);
      if (!dump.empty()) {
        fs::create_directories(dump);
        io::write_obj((fs::path(dump) / (name + ".obj")).string(), c.mesh);
        io::write_xyz((fs::path(dump) / (name + ".xyz")).string(), raw, false);
        std::ofstream truth_file(fs::path(dump) / (name + ".pieces.txt"));  // the truth's piece of each mesh face
        for (const int piece : c.face_piece) truth_file << piece << "\n";
      }
      pipeline::Part cloud;
      cloud.kind = pipeline::PartKind::points;
      const auto t_normals = std::chrono::steady_clock::now();
      cloud.samples = spatial::estimate_normals(raw.points);
      const double normals_ms = ms_since(t_normals);
      double cloud_whole = 0, cloud_ms = 0;
      pipeline::analyze_part(cloud, {}, &cloud_whole);
      cloud_all.normals_ms += normals_ms;
      const Segmentation cseg = pipeline::segment_part(cloud, po, 40, &cloud_ms);
      std::vector<LowerPair> ccls;
      for (const Patch& p : cseg.patches) ccls.push_back(p.symmetry.pair);
      std::vector<double> carea(cloud.samples.size());
      for (std::size_t i = 0; i < carea.size(); ++i) carea[i] = raw.areas(Eigen::Index(i));
      if (cloud.samples.size() != truth.size()) {
        std::printf("%s: normal estimation dropped points; cloud skipped\n", name.c_str());
        continue;
      }
      const Score cs = score(c, truth, cseg.labels, carea, ccls, [&](std::size_t f) { return cseg.patches[f].symmetry; });
      cloud_all.add(cs, cloud_ms, cloud_whole);
      nlohmann::json row = {{"part", name},
                            {"trial", t},
                            {"size", c.size},
                            {"mesh_recall", ms.recall},
                            {"mesh_spurious", ms.spurious},
                            {"mesh_patches", seg.patches.size()},
                            {"cloud_recall", cs.recall},
                            {"cloud_spurious", cs.spurious},
                            {"cloud_patches", cseg.patches.size()},
                            {"mesh_ms", seg_ms},
                            {"cloud_ms", cloud_ms}};
      if (with_peers) {
        // The peers get the same cloud with the same estimated normals.
        const auto t0 = std::chrono::steady_clock::now();
        std::vector<int> labels;
        const auto ransac = peers::cgal_ransac_segments(cloud.samples, labels);
        const double r_ms = ms_since(t0);
        const Score rs = score_peer(c, truth, carea, ransac, labels, cloud.samples);
        ransac_all.add(rs, r_ms, 0);
        const auto t1 = std::chrono::steady_clock::now();
        std::vector<int> glabels;
        const auto grown = peers::cgal_region_growing_segments(cloud.samples, glabels);
        const double g_ms = ms_since(t1);
        const Score gs = score_peer(c, truth, carea, grown, glabels, cloud.samples);
        growing_all.add(gs, g_ms, 0);
        row["cgal_ransac_recall"] = rs.recall, row["cgal_ransac_spurious"] = rs.spurious;
        row["cgal_growing_recall"] = gs.recall, row["cgal_growing_spurious"] = gs.spurious;
      }
      per_part.push_back(row);
      std::printf("%-18s trial %d: mesh recall %5.1f %% (%zu patches, %d spurious), cloud recall %5.1f %% (%zu patches, %d spurious)%s\n",
                  name.c_str(), t, 100 * ms.recall, seg.patches.size(), ms.spurious, 100 * cs.recall, cseg.patches.size(), cs.spurious,
                  with_peers ? (", CGAL RANSAC " + std::to_string(int(std::round(100 * per_part.back()["cgal_ransac_recall"].get<double>()))) +
                                " %, CGAL region growing " +
                                std::to_string(int(std::round(100 * per_part.back()["cgal_growing_recall"].get<double>()))) + " %")
                                   .c_str()
                             : "");
      if (print_misses) {
        for (const std::string& m : ms.misses) std::printf("    mesh  %s\n", m.c_str());
        for (const std::string& m : cs.misses) std::printf("    cloud %s\n", m.c_str());
      }
      std::fflush(stdout);
    }
  }
  std::printf("\n");
  mesh_all.print("reuleaux, meshes");
  cloud_all.print("reuleaux, noisy clouds");
  if (with_peers) {
    ransac_all.print("CGAL Efficient RANSAC, clouds");
    growing_all.print("CGAL region growing, clouds");
  }
  fs::remove_all(dir);
  if (!json_out.empty()) {
    nlohmann::json j = {{"noise", noise},
                        {"points", points},
                        {"trials", trials},
                        {"seed", seed},
                        {"reuleaux_mesh", mesh_all.json()},
                        {"reuleaux_cloud", cloud_all.json()},
                        {"parts", per_part}};
    if (with_peers) j["cgal_ransac"] = ransac_all.json(), j["cgal_region_growing"] = growing_all.json();
    std::ofstream(json_out) << j.dump(1) << "\n";
  }
  return 0;
}
