// The segmentation into patches and features, against composite parts whose pieces are known
// analytically, the printed bolt and nut (pitch from their names), and algebraic identities.
#include <catch2/catch.hpp>

#include <reuleaux/geometry/mesh.hpp>
#include <reuleaux/io/formats.hpp>
#include <reuleaux/pipeline/part.hpp>
#include <reuleaux/segmentation/surface_fit.hpp>
#include <reuleaux/io/write.hpp>
#include <reuleaux/shapes/cad_solids.hpp>
#include <reuleaux/shapes/shapes.hpp>

#include "support.hpp"

#include <map>
#include <random>

using namespace reuleaux;
namespace fs = std::filesystem;

namespace {

/// A generated mesh as the loader prepares one: repaired, with crease-aware normals.
pipeline::Part prepared(const TriangleMesh& m) {
  pipeline::Part part;
  part.mesh = m;
  repair_mesh(part.mesh);
  compute_crease_normals(part.mesh);
  return part;
}

double face_area(const TriangleMesh& m, Eigen::Index f) {
  const Eigen::Vector3d a = m.vertices.col(m.faces(0, f)), b = m.vertices.col(m.faces(1, f)), c = m.vertices.col(m.faces(2, f));
  return 0.5 * (b - a).cross(c - a).norm();
}

/// The composite without its zero-area triangles (a tessellated corner sphere's poles), as the
/// loader drops them, so that its faces and the loaded mesh's stay in step.
shapes::Composite without_zero_area(shapes::Composite c) {
  std::vector<Eigen::Index> kept;
  for (Eigen::Index f = 0; f < c.mesh.faces.cols(); ++f)
    if (face_area(c.mesh, f) > 0) kept.push_back(f);
  Eigen::Matrix3Xi faces(3, Eigen::Index(kept.size()));
  std::vector<int> piece;
  for (std::size_t k = 0; k < kept.size(); ++k)
    faces.col(Eigen::Index(k)) = c.mesh.faces.col(kept[k]), piece.push_back(c.face_piece[std::size_t(kept[k])]);
  c.mesh.faces = faces, c.face_piece = piece;
  return c;
}

/// For each piece, the patch holding most of its area; recall is the area-weighted share of the
/// pieces above `min_share` of the area held by a patch of their class; a spurious patch holds
/// more than 0.5 % of the area but most of no piece.
struct Match {
  std::vector<int> patch_of_piece;  // −1: piece below min_share
  std::vector<double> piece_share;  // of the part's area
  double recall = 0;
  int spurious = 0;  // patches above 0.5 % of the area that hold no piece's majority
};

Match match(const shapes::Composite& c, const std::vector<int>& truth, const std::vector<double>& area, const Segmentation& s, double min_share) {
  const std::size_t P = c.pieces.size(), F = s.patches.size();
  std::vector<std::vector<double>> overlap(P, std::vector<double>(F, 0.0));
  std::vector<double> piece(P, 0.0), patch(F, 0.0);
  double total = 0;
  for (std::size_t e = 0; e < truth.size(); ++e) {
    total += area[e];
    piece[std::size_t(truth[e])] += area[e];
    if (s.labels[e] >= 0) overlap[std::size_t(truth[e])][std::size_t(s.labels[e])] += area[e], patch[std::size_t(s.labels[e])] += area[e];
  }
  Match m;
  m.patch_of_piece.assign(P, -1);
  std::vector<bool> majority(F, false);
  double considered = 0, held = 0;
  for (std::size_t p = 0; p < P; ++p) {
    m.piece_share.push_back(piece[p] / total);
    if (F == 0) break;
    const auto best = std::size_t(std::max_element(overlap[p].begin(), overlap[p].end()) - overlap[p].begin());
    majority[best] = true;  // a patch that holds most of any piece is not spurious
    if (piece[p] < min_share * total) continue;
    m.patch_of_piece[p] = int(best);
    considered += piece[p];
    if (s.patches[best].symmetry.pair == c.pieces[p].truth.pair) held += overlap[p][best];
  }
  for (std::size_t f = 0; f < F; ++f)
    if (!majority[f] && patch[f] > 0.005 * total) ++m.spurious;
  m.recall = held / considered;
  return m;
}

}  // namespace

TEST_CASE("moment sums of pieces add up to the moment matrix of their union, about any origins", "[patches][moments]") {
  test::Rng rng(3);
  const shapes::Shape s = shapes::place(shapes::make("torus"), test::random_motion(rng), 3.0);
  const SurfaceSamples all = quadrature_samples(s.mesh);
  const Eigen::Index half = all.points.cols() / 2;
  // Two halves accumulated about different origins, far from each other and from the part.
  MomentAccumulator a(Eigen::Vector3d(100, -50, 7)), b(Eigen::Vector3d(-3, 40, 1e3));
  for (Eigen::Index i = 0; i < all.points.cols(); ++i) (i < half ? a : b).add(all.points.col(i), all.normals.col(i), all.areas(i));
  MomentSums sum = a.sums();
  sum += b.sums();
  const MomentMatrix whole = moment_matrix(all), parts = moment_matrix(sum);
  CHECK((whole.frame.centroid - parts.frame.centroid).norm() < 1e-9 * (1 + whole.frame.centroid.norm()));
  CHECK(std::abs(whole.frame.scale - parts.frame.scale) < 1e-10 * whole.frame.scale);
  CHECK((whole.C - parts.C).cwiseAbs().maxCoeff() < 1e-9);
  CHECK((whole.D - parts.D).cwiseAbs().maxCoeff() < 1e-9);
}

TEST_CASE("composite meshes: every piece above 3 % found with its class and parameters", "[patches]") {
  test::Rng rng(21);
  const fs::path dir = test::temp_dir("patches_meshes");
  for (const std::string& name : shapes::composite_names()) {
    for (int trial = 0; trial < 2; ++trial) {
      const double scale = std::exp(rng.uniform(std::log(0.5), std::log(20.0)));
      const shapes::Composite c = shapes::place(shapes::make_composite(name), test::random_motion(rng), scale);
      const std::string file = (dir / (name + ".obj")).string();
      io::write_obj(file, c.mesh);
      const pipeline::Part part = pipeline::load_part(file);
      REQUIRE(part.mesh.faces.cols() == Eigen::Index(c.face_piece.size()));  // the loader keeps the faces in order
      const Segmentation s = pipeline::segment_part(part, {}, 40);
      std::vector<double> area(c.face_piece.size());
      for (std::size_t f = 0; f < area.size(); ++f) area[f] = face_area(part.mesh, Eigen::Index(f));
      const Match m = match(c, c.face_piece, area, s, 0.03);
      INFO(name << " trial " << trial << ", scale " << scale << ": " << s.patches.size() << " patches");
      CHECK(m.recall >= 0.95);
      CHECK(m.spurious <= 1);
      for (std::size_t p = 0; p < c.pieces.size(); ++p) {
        if (m.patch_of_piece[p] < 0) continue;
        const Patch& found = s.patches[std::size_t(m.patch_of_piece[p])];
        const shapes::PatchTruth& t = c.pieces[p];
        INFO(t.name << " (" << to_string(t.truth.pair) << ", " << 100 * m.piece_share[p] << " % of the area) as patch " << found.id << " "
                    << to_string(found.symmetry.pair) << " " << to_string(found.surface));
        REQUIRE(found.symmetry.pair == t.truth.pair);
        const shapes::Errors e = shapes::compare(t.truth, found.symmetry);
        CHECK(e.axis_deg <= 1.0);
        CHECK(e.offset <= 0.01);
        CHECK(e.pitch <= 0.02);
        CHECK(e.radius <= 0.02);
        CHECK(found.surface == t.surface);
        if (t.surface == SurfaceType::cone) CHECK(std::abs(found.half_angle - t.half_angle) < 1.0 * M_PI / 180);
        if (t.surface == SurfaceType::torus) CHECK(std::abs(found.minor_radius - t.minor_radius * scale) < 0.02 * t.minor_radius * scale);
      }
    }
  }
  fs::remove_all(dir);
}

TEST_CASE("CAD tessellations as meshes: every B-rep face above 3 % found with its class and surface, nothing invented", "[patches][cad]") {
  // Truth from the B-rep (shapes::cad::composite_of): each triangle's face, each face's CAD type
  // and parameters. MFCAD's two parts with a plane beside a shallow chamfer (a 35° turn, under the
  // crease angle: the plane and the chamfer used to grow as one extrusion), and OpenCASCADE-made
  // parts: a bracket whose planes meet a tangent fillet (they leaned 0.47° into it), a chamfered
  // block, a revolved spline between two flat caps, and a block with every edge filleted (each
  // fillet a strip of long triangles between two dense sphere corners: it grew into its corners as
  // a surface of revolution, and its smooth normals put the axis 7–10 % of the radius off).
  const fs::path dir = test::temp_dir("patches_cad");
  std::vector<std::pair<std::string, std::string>> parts;
  for (const std::string id : {"1-1-8-13-13-23", "1-3-10-13-14-23"})
    parts.emplace_back("mfcad " + id, std::string(REULEAUX_SOURCE_DIR) + "/tests/data/third_party/mfcad/" + id + ".step");
  for (const std::string name : {"bracket", "chamfered_block", "revolved_spline", "filleted_block"}) {
    parts.emplace_back(name, (dir / (name + ".step")).string());
    shapes::cad::write(name, parts.back().second);
  }
  for (const auto& [name, step] : parts) {
    const shapes::Composite c = without_zero_area(shapes::cad::tessellated(step, 0.01, name));
    const std::string file = (dir / "part.obj").string();
    io::write_obj(file, c.mesh);
    const pipeline::Part part = pipeline::load_part(file);
    REQUIRE(part.mesh.faces.cols() == Eigen::Index(c.face_piece.size()));
    const Segmentation s = pipeline::segment_part(part, {}, 40);
    std::vector<double> area(c.face_piece.size());
    for (std::size_t f = 0; f < area.size(); ++f) area[f] = face_area(part.mesh, Eigen::Index(f));
    const Match m = match(c, c.face_piece, area, s, 0.03);
    INFO(name << ": " << s.patches.size() << " patches");
    CHECK(m.spurious == 0);
    for (std::size_t p = 0; p < c.pieces.size(); ++p) {
      if (m.patch_of_piece[p] < 0 || c.pieces[p].truth.pair == LowerPair::insufficient) continue;
      const Patch& found = s.patches[std::size_t(m.patch_of_piece[p])];
      const shapes::PatchTruth& t = c.pieces[p];
      INFO("face " << p << " (" << t.name << ", " << 100 * m.piece_share[p] << " % of the area) as patch " << found.id << " "
                   << to_string(found.symmetry.pair));
      REQUIRE(found.symmetry.pair == t.truth.pair);
      const shapes::Errors e = shapes::compare(t.truth, found.symmetry);
      // Issue #35's goals: normal or axis 0.5°, offset and radius 0.5 % of the size.
      CHECK(e.axis_deg <= 0.5);
      CHECK(e.offset <= 0.005);
      CHECK(e.radius <= 0.005);
    }
  }
  fs::remove_all(dir);
}

TEST_CASE("composite parts as noisy clouds, estimated normals: the large pieces found", "[patches][cloud]") {
  // Short of the mesh results, as the closing note of #15 says: bands narrower than the normal
  // estimate's neighbourhood (a pulley's rims, a flange's edge) blur into their neighbours.
  test::Rng rng(5);
  std::mt19937_64 gen(5);
  for (const char* name : {"stepped_shaft", "nut", "box_with_pins", "capped_extrusion", "cone_on_cylinder"}) {
    const shapes::Composite c = shapes::place(shapes::make_composite(name), test::random_motion(rng), 5.0);
    const std::size_t n = 40000;
    shapes::Shape whole;
    whole.mesh = c.mesh;
    std::vector<Eigen::Index> faces;
    const SurfaceSamples raw = shapes::sample(whole, n, 0.002 * c.size, gen, &faces);
    std::vector<int> truth;
    for (Eigen::Index f : faces) truth.push_back(c.face_piece[std::size_t(f)]);
    pipeline::Part cloud;
    cloud.kind = pipeline::PartKind::points;
    cloud.samples = spatial::estimate_normals(raw.points);
    REQUIRE(cloud.samples.size() == n);
    const Segmentation s = pipeline::segment_part(cloud, {}, 40);
    const std::vector<double> area(n, 1.0);
    const Match m = match(c, truth, area, s, 0.10);
    INFO(name << ": " << s.patches.size() << " patches, recall " << m.recall);
    CHECK(m.recall >= 0.85);
    CHECK(m.spurious <= 1);
    for (std::size_t p = 0; p < c.pieces.size(); ++p) {
      if (m.patch_of_piece[p] < 0) continue;
      const Patch& found = s.patches[std::size_t(m.patch_of_piece[p])];
      INFO(c.pieces[p].name << " found as " << to_string(found.symmetry.pair));
      CHECK(found.symmetry.pair == c.pieces[p].truth.pair);
      const shapes::Errors e = shapes::compare(c.pieces[p].truth, found.symmetry);
      CHECK(e.axis_deg <= 1.0);
      CHECK(e.offset <= 0.01);
      CHECK(e.radius <= 0.02);
    }
  }
}

TEST_CASE("the whole part's symmetry is the intersection of its patches' algebras", "[patches][algebra]") {
  // Independent of the segmentation's own grouping: the whole part is classified by the engine,
  // the intersection is linear algebra over the patches' fitted twists.
  test::Rng rng(8);
  for (const std::string& name : shapes::composite_names()) {
    const shapes::Composite c = shapes::place(shapes::make_composite(name), test::random_motion(rng), 2.0);
    const pipeline::Part part = prepared(c.mesh);
    const TriangleMesh& mesh = part.mesh;
    const Segmentation s = pipeline::segment_part(part, {}, 40);
    const MomentMatrix whole = moment_matrix(quadrature_samples(mesh));
    const Classification wc = classify(whole);
    std::vector<const Symmetry*> all;
    for (const Patch& p : s.patches) all.push_back(&p.symmetry);
    const auto common = common_motions(all, whole.frame, 0.02);
    INFO(name << ": whole part " << to_string(wc.symmetry.pair) << ", intersection of " << s.patches.size() << " patches has dimension "
              << common.size());
    CHECK(int(common.size()) == wc.symmetry.dof());
    // Every common motion is one of the whole part's: it lies in the span of its twists.
    for (const auto& t : common) {
      const Vector6<double> x = whole.frame.to_normalised(t).coeffs.normalized();
      Eigen::MatrixXd B(6, Eigen::Index(wc.symmetry.twists.size()));
      for (std::size_t k = 0; k < wc.symmetry.twists.size(); ++k) B.col(Eigen::Index(k)) = whole.frame.to_normalised(wc.symmetry.twists[k]).coeffs;
      const Vector6<double> residual = x - B * B.colPivHouseholderQr().solve(x);
      CHECK(residual.norm() < 0.02);
    }
  }
}

TEST_CASE("features: a hex head's six faces repeat six times about the axis, a thread's flanks share the pitch", "[patches][features]") {
  test::Rng rng(13);
  const shapes::Composite c = shapes::place(shapes::make_composite("hex_bolt"), test::random_motion(rng), 4.0);
  const Segmentation s = pipeline::segment_part(prepared(c.mesh), {}, 40);
  const auto shank = std::find_if(c.pieces.begin(), c.pieces.end(), [](const shapes::PatchTruth& t) { return t.name == "shank"; });
  REQUIRE(shank != c.pieces.end());
  const Eigen::Vector3d axis = shank->truth.axis_direction.normalized();
  const Feature* pattern = nullptr;
  const Feature* thread = nullptr;
  for (const Feature& f : s.features) {
    if (f.relation == "pattern") pattern = &f;
    if (f.relation == "thread") thread = &f;
  }
  REQUIRE(pattern != nullptr);
  CHECK(pattern->rotational_order == 6);
  CHECK(std::abs(std::abs(pattern->order_axis_direction.normalized().dot(axis)) - 1) < 1e-4);
  REQUIRE(thread != nullptr);
  CHECK(thread->symmetry.pair == LowerPair::helical);
  CHECK(std::abs(thread->symmetry.pitch - 0.2 * 4.0) < 0.01 * 0.2 * 4.0);
  // The hexagon's faces are one prism along the axis.
  const auto prism = std::find_if(s.features.begin(), s.features.end(), [](const Feature& f) { return f.relation == "prism"; });
  REQUIRE(prism != s.features.end());
  CHECK(prism->patches.size() == 6);
  CHECK(std::abs(std::abs(prism->symmetry.direction.dot(axis)) - 1) < 1e-4);
}

TEST_CASE("the printed M5 bolt and nut (david-3dprinting, P1 in their names) give a thread of pitch 1.0", "[patches][third_party]") {
  const fs::path dir = fs::path(REULEAUX_SOURCE_DIR) / "tests/data/third_party/david-3dprinting";
  for (const char* file : {"Sqr4H8L10D5P1.stl", "RNutO8T5P1.stl"}) {
    const pipeline::Part part = pipeline::load_part((dir / file).string());
    const Segmentation s = pipeline::segment_part(part, {}, 40);
    const auto thread = std::find_if(s.features.begin(), s.features.end(), [](const Feature& f) { return f.relation == "thread"; });
    INFO(file);
    REQUIRE(thread != s.features.end());
    CHECK(std::abs(std::abs(thread->symmetry.pitch) - 1.0) < 0.01);
    CHECK(std::abs(thread->symmetry.axis_direction.normalized().z()) > 0.9999);  // the models stand on z
    // Its flanks are the part's two largest helical patches, together over a quarter of the area.
    double flank_area = 0;
    for (int id : thread->patches)
      if (s.patches[std::size_t(id)].symmetry.pair == LowerPair::helical) flank_area += s.patches[std::size_t(id)].area_fraction;
    CHECK(flank_area > 0.25);
  }
}

TEST_CASE("every element is labelled, ids are the patches', areas add up", "[patches]") {
  const shapes::Composite c = shapes::make_composite("flanged_bushing");
  const pipeline::Part part = prepared(c.mesh);
  const TriangleMesh& mesh = part.mesh;
  const Segmentation s = pipeline::segment_part(part, {}, 40);
  REQUIRE(s.labels.size() == std::size_t(mesh.faces.cols()));
  double fractions = 0;
  std::map<int, std::size_t> count;
  for (int l : s.labels) {
    CHECK(l >= 0);
    CHECK(l < int(s.patches.size()));
    ++count[l];
  }
  for (const Patch& p : s.patches) {
    fractions += p.area_fraction;
    CHECK(count[p.id] == p.count);
    for (int nb : p.neighbors) {
      const auto& back = s.patches[std::size_t(nb)].neighbors;
      CHECK(std::find(back.begin(), back.end(), p.id) != back.end());  // neighbourhood is symmetric
    }
  }
  CHECK(std::abs(fractions - 1) < 1e-9);
  for (std::size_t i = 1; i < s.patches.size(); ++i) CHECK(s.patches[i - 1].area >= s.patches[i].area);
}

TEST_CASE("real Kinect scenes (mOSD, per-point labels): the table is one plane", "[patches][third_party][cloud]") {
  // The Kinect's depth error is structured (quantisation stripes, a radial bowl): the tables
  // scatter their normals by about 0.1 rad even with 200-neighbour fits, three times what the
  // PCA noise model predicts, so these scenes need a tolerance to match (the closing note of #15
  // gives the objects' results, which are not yet what the issue asks).
  const fs::path dir = fs::path(REULEAUX_SOURCE_DIR) / "tests/data/third_party/pcl-data/mOSD";
  for (const char* scene : {"learn0.pcd", "learn34.pcd"}) {
    const std::string bytes = test::slurp(dir / scene);
    const io::RawGeometry raw = io::read_pcd(bytes);
    REQUIRE(raw.labels.size() == raw.vertices.cols());
    std::vector<Eigen::Index> keep;
    for (Eigen::Index i = 0; i < raw.vertices.cols(); ++i)
      if (raw.vertices.col(i).allFinite() && raw.labels(i) > 0) keep.push_back(i);
    Eigen::Matrix3Xd points(3, Eigen::Index(keep.size()));
    for (std::size_t k = 0; k < keep.size(); ++k) points.col(Eigen::Index(k)) = raw.vertices.col(keep[k]);
    pipeline::Part cloud;
    cloud.kind = pipeline::PartKind::points;
    cloud.samples = spatial::estimate_normals(points);
    REQUIRE(cloud.samples.size() == keep.size());
    PatchOptions po;
    po.classify.tolerance = 0.12;
    const Segmentation s = pipeline::segment_part(cloud, po, 40);
    std::map<int, double> table;
    double table_points = 0;
    for (std::size_t k = 0; k < keep.size(); ++k)
      if (raw.labels(keep[k]) < 10) ++table[s.labels[k]], ++table_points;
    const auto best = std::max_element(table.begin(), table.end(), [](const auto& a, const auto& b) { return a.second < b.second; });
    INFO(scene << ": " << s.patches.size() << " patches; the table's largest patch holds " << best->second / table_points);
    REQUIRE(best->first >= 0);
    CHECK(best->second / table_points > 0.95);
    CHECK(s.patches[std::size_t(best->first)].symmetry.pair == LowerPair::planar);
  }
}

TEST_CASE("the planes of a closed part's patches have outward normals", "[patches]") {
  // A box and a stepped shaft, in random poses: each plane patch's normal points from the part's
  // centroid through its own (a convex part) or along its samples' outward normals (any part).
  std::mt19937 rng(5);
  std::normal_distribution<double> g;
  for (const char* name : {"box", "capped_cylinder"}) {
    for (int trial = 0; trial < 3; ++trial) {
      const Twist<double> pose(Eigen::Vector3d(g(rng), g(rng), g(rng)), Eigen::Vector3d(g(rng), g(rng), g(rng)) * 10);
      const shapes::Shape s = shapes::place(shapes::make(name), exp(pose), 2);
      const pipeline::Part part = pipeline::mesh_part(s.mesh);
      const Segmentation seg = pipeline::segment_part(part, {}, 40);
      const Eigen::Vector3d c = part.mesh.vertices.rowwise().mean();
      int planes = 0;
      for (const Patch& p : seg.patches) {
        if (p.surface != SurfaceType::plane) continue;
        ++planes;
        INFO(name << " patch " << p.id);
        CHECK(p.symmetry.normal.dot(p.centroid - c) > 0);
      }
      CHECK(planes >= 2);
    }
  }
}

TEST_CASE("a mesh cylinder patch's axis and radius are refitted to its positions where its normals tilt", "[patches][cylinder]") {
  // Samples exactly on an arc of a cylinder (random axis, point, radius, arc of 40–180°), their
  // normals tilted along the axis by ±2° from one end to the other, as a fillet's interpolated
  // normals tilt between the dense blends at its ends. The patch starts from a fit 1° and 5 % of
  // the radius off (where the tilted normals put it); fit_surface with mesh samples must bring axis
  // and radius back to the truth, and leave them alone for a cloud's samples or a nearly flat arc.
  test::Rng rng(17);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Vector3d d = rng.unit(), u = rng.in_ball(10);
    const double r = std::exp(rng.uniform(std::log(0.1), std::log(10.0))), arc = rng.uniform(40, 180) * M_PI / 180, length = 4 * r;
    const auto [e1, e2] = perpendicular_basis(d);
    SurfaceSamples s;
    const int n = 600;
    s.points.resize(3, n), s.normals.resize(3, n), s.areas.setConstant(n, 1.0);
    std::vector<Eigen::Index> all(n);
    for (int i = 0; i < n; ++i) {
      const double phi = rng.uniform(0, arc), h = rng.uniform(-length / 2, length / 2);
      const Eigen::Vector3d radial = std::cos(phi) * e1 + std::sin(phi) * e2;
      s.points.col(i) = u + h * d + r * radial;
      s.normals.col(i) = (radial + std::tan(2 * M_PI / 180 * h / (length / 2)) * d).normalized();
      all[std::size_t(i)] = i;
    }
    Patch p;
    p.centroid = s.points.rowwise().mean();
    p.symmetry.pair = LowerPair::cylindrical;
    const Eigen::Vector3d tilted = (d + std::tan(M_PI / 180) * e2).normalized();
    p.symmetry.axis_direction = tilted, p.symmetry.axis_point = u + 0.05 * r * e1, p.symmetry.radius = 0.95 * r;
    Patch cloud_patch = p;
    fit_surface(p, s, all, 0, 0, true);
    INFO("trial " << trial << ": radius " << r << ", arc " << arc * 180 / M_PI << "°");
    REQUIRE(p.symmetry.pair == LowerPair::cylindrical);
    CHECK(std::abs(p.symmetry.axis_direction.dot(d)) > std::cos(1e-6));
    const Eigen::Vector3d off = p.symmetry.axis_point - u;
    CHECK((off - off.dot(d) * d).norm() < 1e-6 * r);
    CHECK(std::abs(p.symmetry.radius - r) < 1e-6 * r);
    REQUIRE(p.symmetry.twists.size() == 2);
    // The motions are the spin about the true axis and the slide along it: tangent to the surface.
    for (int i = 0; i < n; i += 37) {
      const Eigen::Vector3d q = s.points.col(i) - u, radial = (q - q.dot(d) * d).normalized();
      const Eigen::Vector3d spin = p.symmetry.twists[0].velocity(s.points.col(i)), slide = p.symmetry.twists[1].velocity(s.points.col(i));
      CHECK(std::abs(spin.dot(radial)) < 1e-6 * spin.norm());
      CHECK(std::abs(spin.dot(d)) < 1e-6 * spin.norm());
      CHECK(slide.cross(d).norm() < 1e-6 * slide.norm());
    }
    fit_surface(cloud_patch, s, all, 0, 0, false);
    CHECK(cloud_patch.symmetry.axis_direction == tilted);
  }
  // A 2° arc of radius 1 whose positions scatter by 1e-4 (more than half its depth, 4e-5 RMS from
  // its chord plane) does not fix the axis: the normals' fit stands. Exact, the same arc does.
  std::mt19937 gen(3);
  std::normal_distribution<double> noise(0, 1e-4);
  SurfaceSamples s;
  s.points.resize(3, 200), s.normals.resize(3, 200), s.areas.setConstant(200, 1.0);
  std::vector<Eigen::Index> all(200);
  for (int i = 0; i < 200; ++i) {
    const double phi = 2 * M_PI / 180 * (i % 20) / 19, h = (i / 20) * 0.1;
    s.points.col(i) = Eigen::Vector3d(std::cos(phi), std::sin(phi), h), s.normals.col(i) = Eigen::Vector3d(std::cos(phi), std::sin(phi), 0);
    all[std::size_t(i)] = i;
  }
  SurfaceSamples noisy = s;
  for (int i = 0; i < 200; ++i) noisy.points.col(i) += s.normals.col(i) * noise(gen);
  Patch p;
  p.centroid = s.points.rowwise().mean();
  p.symmetry.pair = LowerPair::cylindrical, p.symmetry.axis_direction = Eigen::Vector3d::UnitZ(), p.symmetry.axis_point = Eigen::Vector3d(0.05, 0, 0);
  p.symmetry.radius = 0.95;
  fit_surface(p, noisy, all, 0, 0, true);
  CHECK(p.symmetry.axis_point == Eigen::Vector3d(0.05, 0, 0));
  fit_surface(p, s, all, 0, 0, true);
  CHECK(p.symmetry.axis_point.head<2>().norm() < 1e-6);
}

namespace {

/// A curved slab: the piece of a thick tube of radius R (outer) and R − t between the angles
/// ±sweep/2 and the heights 0 and length, about the z axis, with `segments` facets across the
/// sweep. Faces 0 … 2·segments − 1 are the outer surface's, the next 2·segments the inner's.
TriangleMesh curved_slab(double R, double t, double sweep, double length, int segments) {
  TriangleMesh m;
  const int n = segments + 1;
  m.vertices.resize(3, 4 * n);
  for (int i = 0; i < n; ++i) {
    const double a = -sweep / 2 + sweep * i / segments;
    for (int k = 0; k < 4; ++k) {
      const double r = k < 2 ? R : R - t, z = k % 2 ? length : 0;
      m.vertices.col(4 * i + k) = Eigen::Vector3d(r * std::cos(a), r * std::sin(a), z);
    }
  }
  std::vector<Eigen::Vector3i> f;
  auto quad = [&](int a, int b, int c, int d) { f.emplace_back(a, b, c), f.emplace_back(a, c, d); };
  for (int i = 0; i < segments; ++i) quad(4 * i, 4 * (i + 1), 4 * (i + 1) + 1, 4 * i + 1);          // outer
  for (int i = 0; i < segments; ++i) quad(4 * i + 2, 4 * i + 3, 4 * (i + 1) + 3, 4 * (i + 1) + 2);  // inner
  for (int i = 0; i < segments; ++i) quad(4 * i, 4 * i + 2, 4 * (i + 1) + 2, 4 * (i + 1));          // z = 0
  for (int i = 0; i < segments; ++i) quad(4 * i + 1, 4 * (i + 1) + 1, 4 * (i + 1) + 3, 4 * i + 3);  // z = length
  quad(0, 1, 3, 2), quad(4 * segments, 4 * segments + 2, 4 * segments + 3, 4 * segments + 1);       // the two sides
  m.faces.resize(3, Eigen::Index(f.size()));
  for (std::size_t i = 0; i < f.size(); ++i) m.faces.col(Eigen::Index(i)) = f[i];
  return m;
}

}  // namespace

TEST_CASE("a shallow arc of a large radius is a cylinder with its far axis, a flat plate a plane", "[patches][cylinder]") {
  // Issue #35: revolutions whose axis lies far outside the part (large-radius arcs, a few degrees
  // of sweep) are told from planes by their curvature over the patch, with the axis where it lies.
  // Slabs of radius 20–200 times their thickness swept over 4–12°, in random poses: the outer and
  // inner faces are cylinders about the slab's axis (within 0.5° and 0.5 % of the radius); the
  // same slab with a radius of 1e6 (flat to the tessellation's rounding) is planar throughout.
  test::Rng rng(23);
  for (int trial = 0; trial < 8; ++trial) {
    const double R = rng.uniform(20, 200), sweep = rng.uniform(4, 12) * M_PI / 180, length = R * sweep * rng.uniform(0.7, 2);
    const SE3<double> pose = test::random_motion(rng);
    TriangleMesh slab = curved_slab(R, 1, sweep, length, 24);
    for (Eigen::Index v = 0; v < slab.vertices.cols(); ++v) slab.vertices.col(v) = pose.R * slab.vertices.col(v) + pose.t;
    const pipeline::Part part = pipeline::mesh_part(slab);
    const Segmentation s = pipeline::segment_part(part, {}, 40);
    const Eigen::Vector3d axis = pose.R.col(2), centre = pose.t;
    INFO("trial " << trial << ": R " << R << ", sweep " << sweep * 180 / M_PI << "°, " << s.patches.size() << " patches");
    for (int face = 0; face < 2; ++face) {
      // The patch holding the outer (face 0) or inner (1) surface's first facet.
      const int label = s.labels[std::size_t(face * 48)];
      REQUIRE(label >= 0);
      const Patch& p = s.patches[std::size_t(label)];
      INFO((face ? "inner" : "outer") << ": " << to_string(p.symmetry.pair) << ", " << 100 * p.area_fraction << " % of the area");
      REQUIRE(p.symmetry.pair == LowerPair::cylindrical);
      CHECK(std::abs(p.symmetry.axis_direction.normalized().dot(axis)) > std::cos(0.5 * M_PI / 180));
      const Eigen::Vector3d off = p.symmetry.axis_point - centre;
      CHECK((off - off.dot(axis) * axis).norm() < 0.005 * R);
      CHECK(std::abs(p.symmetry.radius - (face ? R - 1 : R)) < 0.005 * R);
    }
  }
  TriangleMesh flat = curved_slab(1e6, 1, 1e-5, 10, 24);
  const Segmentation s = pipeline::segment_part(pipeline::mesh_part(flat), {}, 40);
  for (const Patch& p : s.patches) CHECK(p.symmetry.pair == LowerPair::planar);
}

TEST_CASE("the minimum patch area is honoured as documented: small faces above it keep their patch, none below it stays", "[patches]") {
  // Issue #35: patches smaller than about 2 % were merged although the documented minimum is
  // 0.5 % (the seeding used four times the minimum). On the composite meshes and on tessellated
  // CAD parts (the filleted block's short fillets, MFCAD's pockets and steps), every face of
  // 0.6–1.9 % of the area is held mostly by a patch of its class at the default 0.5 %; at 2 % no
  // patch is smaller than 2 % of the area.
  const fs::path dir = test::temp_dir("patches_minimum");
  std::vector<std::pair<std::string, shapes::Composite>> parts;
  for (const std::string& name : shapes::composite_names()) parts.emplace_back(name, shapes::make_composite(name));
  for (const std::string name : {"filleted_block", "bracket"}) {
    const std::string step = (dir / (name + ".step")).string();
    shapes::cad::write(name, step);
    parts.emplace_back(name, without_zero_area(shapes::cad::tessellated(step, 0.01, name)));
  }
  for (const std::string id : {"0-5-10-11-11-23", "1-3-10-13-14-23"}) {
    const std::string step = std::string(REULEAUX_SOURCE_DIR) + "/tests/data/third_party/mfcad/" + id + ".step";
    parts.emplace_back("mfcad " + id, without_zero_area(shapes::cad::tessellated(step, 0.01, id)));
  }
  int small_pieces = 0;
  for (const auto& [name, c] : parts) {
    const pipeline::Part part = prepared(c.mesh);
    if (part.mesh.faces.cols() != Eigen::Index(c.face_piece.size())) continue;
    std::vector<double> area(c.face_piece.size());
    for (std::size_t f = 0; f < area.size(); ++f) area[f] = face_area(part.mesh, Eigen::Index(f));
    const Segmentation s = pipeline::segment_part(part, {}, 40);
    const Match m = match(c, c.face_piece, area, s, 0.006);
    for (std::size_t p = 0; p < c.pieces.size(); ++p) {
      if (m.piece_share[p] < 0.006 || m.piece_share[p] > 0.019 || c.pieces[p].truth.pair == LowerPair::insufficient) continue;
      ++small_pieces;
      INFO(name << ": " << c.pieces[p].name << ", " << 100 * m.piece_share[p] << " % of the area");
      REQUIRE(m.patch_of_piece[p] >= 0);
      CHECK(s.patches[std::size_t(m.patch_of_piece[p])].symmetry.pair == c.pieces[p].truth.pair);
    }
    PatchOptions coarse;
    coarse.min_area_fraction = 0.02;
    for (const Patch& p : pipeline::segment_part(part, coarse, 40).patches) {
      INFO(name << " at 2 %: patch " << p.id << " " << to_string(p.symmetry.pair));
      CHECK(p.area_fraction >= 0.02 * (1 - 1e-9));
    }
  }
  CHECK(small_pieces >= 8);
  fs::remove_all(dir);
}
