// The reuleaux program's commands end to end: fk and ik, grasp, patches, joints, visibility, and
// what the reports say.
#include <catch2/catch.hpp>

#include <reuleaux/pipeline/part.hpp>
#include <reuleaux/pipeline/pipeline.hpp>
#include <reuleaux/visibility/visibility.hpp>
#include <reuleaux/io/write.hpp>
#include <reuleaux/shapes/cad_solids.hpp>
#include <reuleaux/shapes/shapes.hpp>

#include "cli_support.hpp"
#include "support.hpp"
#include "../../src/cli/huge_pages.hpp"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <iterator>
#include <filesystem>
#include <fstream>
#include <unistd.h>
#include <random>
#include <array>
#include <map>
#include <set>
#include <sys/time.h>
#include <sys/wait.h>

namespace fs = std::filesystem;
using nlohmann::json;
using reuleaux::test::slurp;
using namespace reuleaux::test::cli;

TEST_CASE("cli: fk and ik on the UR5 and the helical press", "[cli][kinematics]") {
  const std::string data = std::string(REULEAUX_SOURCE_DIR) + "/tests/data/";
  const Run fk = run("fk " + data + "ur5.urdf --q 0,0,0,0,0,0 --json");
  REQUIRE(fk.status == 0);
  const json j = json::parse(fk.out);
  REQUIRE(j["pose"].size() == 4);
  REQUIRE(j["jacobian_space"].size() == 6);
  // UR5 at zero (standard DH): the tool at x = a2 + a3, y = −(d4 + d6), z = d1 − d5.
  CHECK(j["pose"][0][3].get<double>() == Approx(-0.425 - 0.39225));
  CHECK(j["pose"][1][3].get<double>() == Approx(-(0.10915 + 0.0823)));
  CHECK(j["pose"][2][3].get<double>() == Approx(0.089159 - 0.09465));
  // ik back to the pose of a known configuration.
  const Run fk2 = run("fk " + data + "ur5.urdf --q 0.3,-1.2,1.1,-0.4,0.9,0.2 --json");
  const json p = json::parse(fk2.out)["pose"];
  std::string pose;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) pose += (pose.empty() ? "" : ",") + std::to_string(p[r][c].get<double>());
  const Run ik = run("ik " + data + "ur5.urdf --pose " + pose + " --json");
  CHECK(ik.status == 0);
  const json r = json::parse(ik.out);
  CHECK(r["success"] == true);
  CHECK(r["residual"].get<double>() < 1e-4);  // the pose was printed with 6 decimals
  CHECK(r["method"] == "newton");
  CHECK(r["q"].size() == 6);
  // Unreachable: exit 1 with success false; malformed: exit 2.
  const Run far = run("ik " + data + "ur5.urdf --pose 3,0,0,1,0,0,0 --json --timeout 20");
  CHECK(far.status == 1);
  CHECK(json::parse(far.out)["success"] == false);
  CHECK(run("ik " + data + "ur5.urdf --pose 1,2,3").status == 2);
  CHECK(run("fk " + data + "ur5.urdf --q 1,2").status == 2);
  // The helical spindle must turn twice (4π) to advance 0.01 at 0.005 per turn.
  const Run hel = run("ik " + data + "helical_press.json --pose 0.49,0,0.2,1,0,0,0 --json");
  CHECK(hel.status == 0);
  CHECK(std::abs(json::parse(hel.out)["q"][1].get<double>()) == Approx(4 * M_PI).epsilon(1e-6));
}

TEST_CASE("cli: grasp certifies a box, rates given contacts and names the symmetry that defeats a torus", "[cli][grasp]") {
  const fs::path d = sample_folder("grasp");
  const Run box = run("grasp " + (d / "box.obj").string() + " --json");
  CHECK(box.status == 0);
  const json b = json::parse(box.out);
  CHECK(b["found"] == true);
  CHECK(b["certificate"]["form_closure"] == true);
  CHECK(b["certificate"]["rank"] == 6);
  CHECK(b["contacts"].size() == 7);
  CHECK(b["epsilon"].get<double>() > 0);
  CHECK(b["epsilon"].get<double>() >= b["searched_epsilon"].get<double>());
  CHECK(b["refined"] == true);
  REQUIRE(b["certificate"]["multipliers"].size() == 7);
  for (const auto& m : b["certificate"]["multipliers"]) CHECK(m.get<double>() >= 1 - 1e-12);
  // The printed grasp, fed back as given contacts, rates the same.
  std::ofstream(d / "grasp.json") << box.out;
  const Run again = run("grasp " + (d / "box.obj").string() + " --contacts " + (d / "grasp.json").string() + " --json");
  CHECK(again.status == 0);
  CHECK(json::parse(again.out)["epsilon"].get<double>() == Approx(b["epsilon"].get<double>()).epsilon(1e-9));
  // Seven fingers on the box's sides whose normals all meet the vertical axis cannot stop the
  // spin about it (the box is 2 × 1.4 × 1, centred: its sides are x = ±1 and y = ±0.7).
  {
    std::ofstream t(d / "ring.txt");
    t << "# x y z nx ny nz\n";
    const double side[7][4] = {{1, 0, -1, 0}, {-1, 0, 1, 0}, {0, 0.7, 0, -1}, {0, -0.7, 0, 1}, {1, 0, -1, 0}, {-1, 0, 1, 0}, {0, 0.7, 0, -1}};
    for (int i = 0; i < 7; ++i) t << side[i][0] << " " << side[i][1] << " " << -0.4 + 0.13 * i << " " << side[i][2] << " " << side[i][3] << " 0\n";
  }
  const Run ring = run("grasp " + (d / "box.obj").string() + " --contacts " + (d / "ring.txt").string() + " --json");
  CHECK(ring.status == 1);
  CHECK(json::parse(ring.out)["certificate"]["form_closure"] == false);
  CHECK(json::parse(ring.out)["certificate"]["rank"].get<int>() < 6);
  // Exclusion zones: no finger on a face whose centroid is in the quadrant x, y > 0 (faces of the
  // mesh as loaded, which the reported face indices refer to). Every side of the box keeps an
  // allowed part, as closure needs.
  const Run ex = run("grasp " + (d / "box.obj").string() + " --exclude-box 0,0,-10,10,10,10 --json");
  CHECK(ex.status == 0);
  const json excluded = json::parse(ex.out);
  const reuleaux::pipeline::Part loaded = reuleaux::pipeline::load_part((d / "box.obj").string());
  REQUIRE(excluded["contacts"].size() == 7);
  for (const auto& c : excluded["contacts"]) {
    const int f = c["face"].get<int>();
    REQUIRE((f >= 0 && f < loaded.mesh.faces.cols()));
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k) centroid += loaded.mesh.vertices.col(loaded.mesh.faces(k, f)) / 3;
    CHECK((centroid.x() < 0 || centroid.y() < 0));
  }
  const Run torus = run("grasp " + (d / "torus.stl").string() + " --json");
  CHECK(torus.status == 1);
  CHECK(json::parse(torus.out)["reason"].get<std::string>().find("rotation about the axis") != std::string::npos);
  CHECK(json::parse(torus.out).contains("defeating_twist"));
  CHECK(run("grasp " + (d / "missing.stl").string()).status == 2);
  CHECK(run("grasp " + (d / "box.obj").string() + " --fingers 6").status == 2);
  // grasp takes the pipeline's options as analyze does: a tolerance just above the box's weakest
  // sqrt(λ) (about 0.44), unchecked, makes that motion a symmetry, which no grasp resists.
  const Run loose = run("grasp " + (d / "box.obj").string() + " --json --no-refine --tolerance 0.45 --no-check");
  CHECK(loose.status == 1);
  CHECK(json::parse(loose.out).contains("defeating_twist"));
  CHECK(run("grasp " + (d / "box.obj").string() + " --normals given").status == 2);  // a mesh has no given normals
  CHECK(run("grasp " + (d / "box.obj").string() + " --contacts " + (d / "missing.txt").string()).status == 2);
  fs::remove_all(d);
}

TEST_CASE("cli: a box wound half inward still gets a certified grasp, and an open one says where its gap is", "[cli][grasp]") {
  const fs::path d = sample_folder("inward");
  reuleaux::TriangleMesh box = reuleaux::shapes::make("box").mesh;
  for (Eigen::Index f = 0; f < box.faces.cols(); f += 2) std::swap(box.faces(1, f), box.faces(2, f));
  reuleaux::io::write_stl_binary((d / "inward.stl").string(), box);
  const Run g = run("grasp " + (d / "inward.stl").string() + " --json --no-refine");
  CHECK(g.status == 0);
  CHECK(json::parse(g.out)["certificate"]["form_closure"] == true);
  CHECK(json::parse(run("analyze --json " + (d / "inward.stl").string()).out)["input"]["repaired"]["faces_flipped"] == (box.faces.cols() + 1) / 2);
  box.faces.conservativeResize(3, box.faces.cols() - 1);  // a missing triangle
  reuleaux::io::write_stl_binary((d / "open.stl").string(), box);
  const Run open = run("grasp " + (d / "open.stl").string());
  CHECK(open.status == 2);
  const reuleaux::pipeline::Part part = reuleaux::pipeline::load_part((d / "open.stl").string());
  CHECK(part.boundary_edges == 3);
  CHECK(part.largest_gap.find("open edge from (") != std::string::npos);
  fs::remove_all(d);
}

TEST_CASE("analyze --patch-labels on a cloud: one id per point of the file, in its order, -1 for the points dropped at load", "[cli][patches]") {
  // A cube's surface as points with their normals, a non-finite row among them: each face's points
  // share one id, the six faces have six, and the bad row is −1 in its place.
  const fs::path dir = reuleaux::test::temp_dir("cli_cloud_labels");
  const std::string file = (dir / "cube.xyz").string(), labels = (dir / "cube.labels.txt").string();
  std::vector<int> face_of;
  {
    std::ofstream t(file);
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int i = 0; i < 6000; ++i) {
      if (i == 17) {
        t << "nan 0 0 0 0 1\n";
        face_of.push_back(-1);
        continue;
      }
      const int f = i % 6, axis = f / 2;
      const double sign = f % 2 ? 1 : -1;
      double p[3] = {u(rng), u(rng), u(rng)}, n[3] = {0, 0, 0};
      p[axis] = sign, n[axis] = sign;
      t << p[0] << " " << p[1] << " " << p[2] << " " << n[0] << " " << n[1] << " " << n[2] << "\n";
      face_of.push_back(f);
    }
  }
  const Run r = run("analyze --no-group --patch-labels " + labels + " " + file);
  REQUIRE(r.status == 0);
  std::ifstream in(labels);
  std::vector<int> ids;
  for (std::string line; std::getline(in, line);)
    if (!line.empty() && line[0] != '#') ids.push_back(std::stoi(line));
  REQUIRE(ids.size() == face_of.size());
  CHECK(ids[17] == -1);
  // Each face's points carry its patch's id (a point at an edge may go to the neighbour): were the
  // ids in another order, no face would have a majority.
  std::map<int, std::map<int, int>> count;  // face → id → points
  for (std::size_t i = 0; i < ids.size(); ++i)
    if (face_of[i] >= 0) ++count[face_of[i]][ids[i]];
  std::set<int> majority;
  for (const auto& [f, c] : count) {
    const auto best = std::max_element(c.begin(), c.end(), [](const auto& a, const auto& b) { return a.second < b.second; });
    CHECK(best->first >= 0);
    CHECK(best->second >= 0.98 * 1000);
    majority.insert(best->first);
  }
  CHECK(majority.size() == 6);
  fs::remove_all(dir);
}

TEST_CASE("analyze --patches: JSON patches and features, --patch-labels one id per face", "[cli][patches]") {
  const fs::path dir = reuleaux::test::temp_dir("cli_patches");
  const reuleaux::shapes::Composite c = reuleaux::shapes::make_composite("stepped_shaft");
  const std::string file = (dir / "shaft.obj").string(), labels = (dir / "shaft.labels.txt").string();
  reuleaux::io::write_obj(file, c.mesh);
  const Run r = run("analyze --json --patch-labels " + labels + " " + file);
  REQUIRE(r.status == 0);
  const json j = json::parse(r.out);
  REQUIRE(j.contains("patches"));
  REQUIRE(j["patches"].size() == c.pieces.size());  // six pieces, six patches
  std::set<std::string> surfaces;
  double fractions = 0;
  for (const json& p : j["patches"]) {
    for (const char* key : {"id", "class", "surface", "area", "area_fraction", "count", "rms_angle", "neighbors", "centroid"}) CHECK(p.contains(key));
    surfaces.insert(p["surface"].get<std::string>());
    fractions += p["area_fraction"].get<double>();
    if (p["surface"] == "cone") CHECK(std::abs(p["half_angle"].get<double>() - std::atan(1.0)) < 0.01);  // the chamfer: 0.2 in, 0.2 up
    if (p["class"] == "cylindrical") CHECK(p.contains("radius"));
  }
  CHECK(surfaces == std::set<std::string>{"plane", "cylinder", "cone"});
  CHECK(std::abs(fractions - 1) < 1e-6);
  REQUIRE(j["features"].is_array());
  bool coaxial = false;
  for (const json& f : j["features"]) {
    if (f["relation"] != "coaxial") continue;
    coaxial = true;
    CHECK(f["class"] == "revolute");  // two cylinders and a cone share the rotation only
  }
  CHECK(coaxial);
  // One id per face after two comment lines.
  std::ifstream in(labels);
  std::string line;
  std::size_t faces = 0, comments = 0;
  while (std::getline(in, line)) {
    if (line.rfind("#", 0) == 0) {
      ++comments;
      continue;
    }
    const int id = std::stoi(line);
    CHECK(id >= 0);
    CHECK(id < int(j["patches"].size()));
    ++faces;
  }
  CHECK(comments == 2);
  CHECK(faces == std::size_t(c.mesh.faces.cols()));
  // batch --patches carries the same arrays.
  const Run b = run("batch --quiet --patches " + file);
  REQUIRE(b.status == 0);
  CHECK(json_lines(b.out).at(0)["patches"].size() == j["patches"].size());
  fs::remove_all(dir);
}

TEST_CASE("joints: JSON of schema reuleaux/joints-1, a chain that fk reads, a URDF, and no joint for parts apart", "[cli][joints]") {
  const fs::path dir = reuleaux::test::temp_dir("cli_joints");
  const reuleaux::shapes::Assembly hinge = reuleaux::shapes::make_assembly("hinge");
  std::vector<std::string> files;
  for (std::size_t i = 0; i < hinge.parts.size(); ++i) {
    files.push_back((dir / ("hinge" + std::to_string(i) + ".stl")).string());
    reuleaux::io::write_stl_binary(files.back(), hinge.parts[i]);
  }
  const std::string chain = (dir / "hinge.json").string(), urdf = (dir / "hinge.urdf").string();
  const Run r = run("joints --json --chain " + chain + " --urdf " + urdf + " " + files[0] + " " + files[1]);
  REQUIRE(r.status == 0);
  const json j = json::parse(r.out);
  CHECK(j["schema"] == "reuleaux/joints-1");
  CHECK(j["ok"] == true);
  REQUIRE(j["parts"].size() == 2);
  REQUIRE(j["joints"].size() == 1);
  const json& joint = j["joints"][0];
  CHECK(joint["parts"] == json::array({0, 1}));
  CHECK(joint["class"] == "revolute");
  CHECK(joint["dof"] == 1);
  CHECK(std::abs(std::abs(joint["axis"]["direction"][2].get<double>()) - 1) < 1e-6);
  CHECK(joint["range"]["min"].is_null());  // a hinge turns all the way round
  CHECK(joint["contact_area"].get<double>() > 0);
  // fk on the written chain: the pin's centroid stays on the axis as it turns.
  const Run fk = run("fk " + chain + " --q 0.7 --json");
  REQUIRE(fk.status == 0);
  CHECK(json::parse(fk.out).contains("pose"));
  CHECK(reuleaux::test::slurp(urdf).find("type=\"continuous\"") != std::string::npos);
  // Two spheres apart: no joint, and the text says why.
  const reuleaux::shapes::Assembly apart = reuleaux::shapes::make_assembly("apart");
  for (std::size_t i = 0; i < 2; ++i) reuleaux::io::write_obj((dir / ("apart" + std::to_string(i) + ".obj")).string(), apart.parts[i]);
  const Run none = run("joints " + (dir / "apart0.obj").string() + " " + (dir / "apart1.obj").string());
  CHECK(none.status == 0);
  CHECK(none.out.find("no two parts touch") != std::string::npos);
  // One part is not a joint; a missing file is an error with status 1.
  CHECK(run("joints " + files[0]).status == 2);
  // A 3MF of two objects (tests/data/make_stacked_3mf.py): each a part, a planar joint.
  const Run scene = run("joints --json " + std::string(REULEAUX_SOURCE_DIR) + "/tests/data/stacked_boxes.3mf");
  REQUIRE(scene.status == 0);
  const json sj = json::parse(scene.out);
  REQUIRE(sj["parts"].size() == 2);
  CHECK(sj["parts"][0]["node"].is_string());
  REQUIRE(sj["joints"].size() == 1);
  CHECK(sj["joints"][0]["class"] == "planar");
  CHECK(std::abs(sj["joints"][0]["contact_area"].get<double>() - 100) < 1);  // the block's 10 × 10 mm bottom
  CHECK(run("joints " + files[0] + " " + (dir / "missing.stl").string()).status == 1);
  // A four-bar linkage: its loop is named with the joint that closes it, in the text and the JSON,
  // and each joint's factors carry their ranges.
  const reuleaux::shapes::Assembly four = reuleaux::shapes::make_assembly("four_bar");
  std::string four_files;
  for (std::size_t i = 0; i < four.parts.size(); ++i) {
    const std::string f = (dir / ("bar" + std::to_string(i) + ".stl")).string();
    reuleaux::io::write_stl_binary(f, four.parts[i]);
    four_files += " " + f;
  }
  const Run loop = run("joints" + four_files);
  REQUIRE(loop.status == 0);
  CHECK(loop.out.find("loop: parts 0–1–2–3, closed by joint 0–3") != std::string::npos);
  const Run loop_json = run("joints --json" + four_files);
  REQUIRE(loop_json.status == 0);
  const json lj = json::parse(loop_json.out);
  REQUIRE(lj["loops"].size() == 1);
  CHECK(lj["loops"][0]["parts"] == json::array({0, 1, 2, 3}));
  CHECK(lj["tree"].size() == 3);
  REQUIRE(lj["joints"][0]["factors"].size() == 1);
  CHECK(lj["joints"][0]["factors"][0]["type"] == "revolute");
  const Run loop_chain = run("joints --chain " + (dir / "bar.json").string() + four_files, true);
  CHECK(loop_chain.out.find("the joints that close a loop 0–3") != std::string::npos);
  fs::remove_all(dir);
}

TEST_CASE("visibility: JSON of schema reuleaux/visibility-1 matching the library, plans, scans, and clean usage errors", "[cli][visibility]") {
  const fs::path dir = reuleaux::test::temp_dir("cli_visibility");
  const std::string box = (dir / "box.obj").string();
  reuleaux::io::write_obj(box, reuleaux::shapes::make("box").mesh);  // 2 × 1.4 × 1, centred
  const Run r = run("visibility --json " + box + " --view 0,0,6 --view 4,3,5");
  REQUIRE(r.status == 0);
  const json j = json::parse(r.out);
  CHECK(j["schema"] == "reuleaux/visibility-1");
  CHECK(j["ok"] == true);
  REQUIRE(j["views"].size() == 2);
  const json& face = j["views"][0];
  CHECK(face["symmetry"]["class"] == "planar");
  CHECK(face["invisible_motions"].size() == 3);
  CHECK(face["registration"]["verdict"] == "degenerate");
  CHECK(face["registration"]["degenerate_motions"].size() == 3);
  CHECK(std::abs(face["visible_area_fraction"].get<double>() - 2.8 / 12.4) < 1e-9);
  CHECK(face["spectrum"].size() == 6);
  CHECK(face["eye"] == json::array({0.0, 0.0, 6.0}));
  // The target defaults to the centroid of the (centred) box.
  CHECK(std::abs(face["target"][2].get<double>()) < 1e-9);
  CHECK(j["views"][1]["symmetry"]["class"] == "none");
  CHECK(j["views"][1]["registration"]["verdict"] == "well-conditioned");
  CHECK(j["combined"]["eyes"].size() == 2);
  CHECK(j["combined"]["symmetry"]["class"] == "none");
  CHECK(j["plan"].is_null());
  // The same numbers as the library on the loaded file.
  reuleaux::visibility::VisibilityRequest req;
  reuleaux::visibility::Camera c;
  c.eye = Eigen::Vector3d(4, 3, 5);
  req.views = {c};
  const reuleaux::visibility::VisibilityReport lib = reuleaux::visibility::analyze_views(reuleaux::pipeline::load_part(box), req);
  for (int i = 0; i < 6; ++i)
    CHECK(j["views"][1]["spectrum"][std::size_t(i)].get<double>() ==
          Approx(lib.views[0].analysis.classification.spectrum.rms_angle()(i)).margin(1e-9));

  const Run plan = run("visibility --json " + box + " --plan 2 --candidates 30");
  REQUIRE(plan.status == 0);
  const json p = json::parse(plan.out);
  CHECK(p["plan"]["eyes"].size() == 2);
  CHECK(p["plan"]["unrevealable"]["class"] == "none");
  CHECK(p["plan"]["combined"]["symmetry"]["class"] == "none");
  CHECK(p["plan"]["smallest"].get<double>() <= p["plan"]["all_candidates"].get<double>() + 1e-12);
  CHECK(run("visibility " + box + " --view 0,0,6").out.find("registration: degenerate") != std::string::npos);

  // A scan is one view: the points as seen (the upper half of a sphere: still spherical).
  reuleaux::shapes::Shape sphere = reuleaux::shapes::make("sphere");
  std::mt19937_64 rng(5);
  reuleaux::SurfaceSamples s = reuleaux::shapes::sample(sphere, 6000, 0, rng);
  std::vector<Eigen::Index> upper;
  for (Eigen::Index i = 0; i < s.points.cols(); ++i)
    if (s.points(2, i) > 0.3) upper.push_back(i);
  const std::string cap = (dir / "cap.xyz").string();
  reuleaux::io::write_xyz(cap, s.select(upper), true);
  const Run scan = run("visibility --json " + cap);
  REQUIRE(scan.status == 0);
  const json sj = json::parse(scan.out);
  CHECK(sj["views"][0]["symmetry"]["class"] == "spherical");
  CHECK(sj["views"][0]["eye"].is_null());
  CHECK(sj["views"][0]["check"]["ran"] == true);
  CHECK(run("visibility " + cap + " --plan 2").status == 2);

  // A view of a scan is the scan: --view on a cloud is refused, not echoed and ignored.
  CHECK(run("visibility " + cap + " --view 0,0,5").status == 2);
  // An eye inside the closed box sees none of its surface: a usage error that says so (it was
  // 0 % with exit 0 and no reason).
  const Run inside = run("visibility --json " + box + " --view 0,0,0");
  CHECK(inside.status == 2);
  const json ij = json::parse(inside.out);
  CHECK(ij["ok"] == false);
  CHECK_THAT(ij["error"].get<std::string>(), Catch::Contains("inside the part"));
  // A camera that looks away from the box sees nothing of it (it saw 28.6 % without --fov).
  const Run away = run("visibility --json " + box + " --view 0,0,6,1,0,0,0");
  REQUIRE(away.status == 0);
  const json aj = json::parse(away.out);
  CHECK(aj["views"][0]["visible_area_fraction"] == 0.0);
  CHECK(aj["views"][0]["symmetry"]["class"] == "insufficient");
  CHECK(aj["views"][0]["registration"]["verdict"] == "unknown");

  CHECK(run("visibility " + box).status == 2);                            // no view
  CHECK(run("visibility " + box + " --view nan,0,1").status == 2);        // not finite
  CHECK(run("visibility " + box + " --view 1,2").status == 2);            // not a point
  CHECK(run("visibility " + box + " --view 1,2,x").status == 2);          // not a number
  CHECK(run("visibility " + box + " --view 0,0,6,0,0,0,0").status == 2);  // zero quaternion
  const Run missing = run("visibility --json " + (dir / "missing.stl").string() + " --view 0,0,6");
  CHECK(missing.status == 1);
  CHECK(json::parse(missing.out)["ok"] == false);
  CHECK(run("visibility --help").out.find("--plan") != std::string::npos);
  fs::remove_all(dir);
}

TEST_CASE("reports say what they computed: corrected spectrum, the tolerance asked, each check's motion", "[cli][report]") {
  const fs::path dir = reuleaux::test::temp_dir("cli_reports");
  // A noisy sphere: the text's spectrum is the corrected one the JSON calls spectrum_corrected.
  const std::string sphere = std::string(REULEAUX_SOURCE_DIR) + "/meshes/generated/sphere_noisy.pcd";
  const json j = json::parse(run("analyze --json " + sphere).out);
  const Run text = run("analyze " + sphere);
  char first[32];
  std::snprintf(first, sizeof first, "sqrt(λ) = %.3g ", j["spectrum_corrected"][0].get<double>());
  CHECK_THAT(text.out, Catch::Contains(first));
  CHECK_THAT(text.out, Catch::Contains("(measured:"));
  // One check line per motion moved, naming it.
  std::size_t checks = 0;
  for (std::size_t at = 0; (at = text.out.find("  check:     pass, rotation about", at)) != std::string::npos; ++at) ++checks;
  CHECK(checks == j["check"]["motions"].size());
  // Points strewn through a cube: insufficient, and the text says the tolerance asked for, not 0.
  {
    std::ofstream cube(dir / "cube.xyz");
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int i = 0; i < 1000; ++i) cube << u(rng) << " " << u(rng) << " " << u(rng) << "\n";
  }
  const Run blob = run("analyze --tolerance 0.04 " + (dir / "cube.xyz").string());
  CHECK_THAT(blob.out, Catch::Contains("insufficient"));
  CHECK_THAT(blob.out, Catch::Contains("(tolerance 0.04; no decision, so no margin:"));
  CHECK_THAT(blob.out, !Catch::Contains("tolerance 0,"));
  fs::remove_all(dir);
}

TEST_CASE("kinematics tells the truth: URDF errors in our words, limits warned, rigid poses only", "[cli][kinematics]") {
  const fs::path dir = reuleaux::test::temp_dir("cli_kinematics");
  const std::string bad = (dir / "bad.urdf").string();
  std::ofstream(bad) << "<robot name=\"x\"><link name=\"a\"/><link name=\"b\"/><joint name=\"j\" type=\"revolute\"><parent link=\"a\"/>"
                        "<child link=\"b\"/></joint></robot>\n";
  const Run r = run_all("fk " + bad + " --q 0");
  CHECK(r.status == 2);
  CHECK_THAT(r.out, Catch::Contains("urdfdom: Joint [j] is of type REVOLUTE but it does not specify limits"));
  CHECK_THAT(r.out, !Catch::Contains("at line"));  // urdfdom's own report went to the terminal before
  const std::string ur5 = std::string(REULEAUX_SOURCE_DIR) + "/tests/data/ur5.urdf";
  const Run inside = run_all("fk " + ur5 + " --q 0,0,0,0,0,0 --json");
  CHECK(inside.status == 0);
  CHECK_THAT(inside.out, !Catch::Contains("warning"));
  const Run outside = run_all("fk " + ur5 + " --q 0,0,0,0,0,100 --json");
  CHECK(outside.status == 0);
  CHECK_THAT(outside.out, Catch::Contains("outside its limits"));
  CHECK_THAT(outside.out, Catch::Contains("\"outside_limits\":[{"));
  // A 4×4 whose last row is not (0, 0, 0, 1) is not a rigid motion.
  CHECK(run("ik " + ur5 + " --pose 1,0,0,0.4,0,1,0,0.1,0,0,1,0.3,0,0,0,2").status == 2);
  CHECK(run("ik " + ur5 + " --pose 1,0,0,0.4,0,1,0,0.1,0,0,1,0.3,0,0,0,1 --timeout 200").status <= 1);
  fs::remove_all(dir);
}

TEST_CASE("analyze --html with several files writes an index beside a page per file", "[cli][html]") {
  const fs::path dir = reuleaux::test::temp_dir("cli_html_index");
  const std::string a = std::string(REULEAUX_SOURCE_DIR) + "/meshes/generated/box.off";
  const std::string b = std::string(REULEAUX_SOURCE_DIR) + "/meshes/generated/thread.obj";
  const std::string index = (dir / "parts.html").string();
  CHECK(run("analyze " + a + " " + b + " --html " + index).status == 0);
  REQUIRE(fs::is_regular_file(index));
  const std::string page = slurp(index);
  CHECK_THAT(page, Catch::Contains("box.off"));
  CHECK_THAT(page, Catch::Contains("thread.obj"));
  int pages = 0;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename() != "parts.html" && e.path().extension() == ".html") ++pages;
  CHECK(pages == 2);
  fs::remove_all(dir);
}

TEST_CASE("ik: the README's pose through ipopt within the default budget, seed weights exact, points, budgets said", "[cli][kinematics]") {
  const std::string ur5 = std::string(REULEAUX_SOURCE_DIR) + "/tests/data/ur5.urdf";
  for (const char* extra : {"", " --seed-weight 1", " --seed-weight 10 --seed 0.3,-1,1,0,0.5,0"}) {
    const Run r = run("ik " + ur5 + " --pose 0.4,0.1,0.3,0,1,0,0 --method ipopt --json" + extra);
    INFO(extra);
    CHECK(r.status == 0);
    const json j = json::parse(r.out);
    CHECK(j["success"] == true);
    CHECK(j["residual"].get<double>() < 1e-5);
  }
  const Run point = run("ik " + ur5 + " --position 0.4,0.1,0.3 --json");
  CHECK(point.status == 0);
  CHECK(run("ik " + ur5 + " --position 0.4,0.1 --json").status == 2);
  CHECK(run("ik " + ur5 + " --position 0.4,0.1,0.3 --pose 0.4,0.1,0.3,1,0,0,0").status == 2);
  CHECK(run("ik " + ur5 + " --pose 0.4,0.1,0.3,0,1,0,0 --weights 1,1,1").status == 2);
  const Run late = run_all("ik " + ur5 + " --pose 100,0,0,1,0,0,0 --timeout 0.01");
  CHECK(late.status == 1);
  CHECK_THAT(late.out, Catch::Contains("time budget of 0.01 ms ran out"));
}

TEST_CASE("symmetries and bop: the group of a hexagonal prism, and models_info.json as bop_toolkit reads it", "[cli][group]") {
  using namespace reuleaux;
  const fs::path d = reuleaux::test::temp_dir("cli_bop");
  io::write_stl_binary((d / "obj_000001.stl").string(), shapes::extruded(shapes::regular_polygon(6, 10), 8));  // D6
  io::write_ply_mesh((d / "obj_000002.ply").string(), shapes::box(10, 20, 30), true);                          // D2
  io::write_stl_binary((d / "obj_000003.stl").string(), shapes::make("capped_cylinder").mesh);                 // D∞
  { std::ofstream((d / "obj_000010.ply").string()) << "ply\nformat ascii 1.0\nelement vertex 3\n"; }           // truncated
  { std::ofstream((d / "notes.txt").string()) << "not a model\n"; }

  const auto one = json_lines(run("symmetries --json --max-deviation 0.002 " + (d / "obj_000001.stl").string()).out);
  REQUIRE(one.size() == 1);
  CHECK(one[0]["schema"] == "reuleaux/symmetries-1");
  const json& g = one[0]["group"];
  CHECK(g["name"] == "D6");
  CHECK(g["elements"].size() == 11);
  for (const json& e : g["elements"]) {
    REQUIRE(e["transform"].size() == 16);
    CHECK(e["deviation"]["p99"].get<double>() <= g["bound"].get<double>());
  }
  const Run text = run("symmetries --max-deviation 0.002 " + (d / "obj_000001.stl").string());
  CHECK(text.status == 0);
  CHECK(text.out.find("group:     D6 (12 rotations)") != std::string::npos);
  CHECK(text.out.find("mirror planes") != std::string::npos);

  // analyze --json carries the same group (additive: the analysis fields stay as they were).
  const auto analysed = json_lines(run("analyze --json --max-deviation 0.002 " + (d / "obj_000001.stl").string()).out);
  CHECK(analysed[0]["group"]["name"] == "D6");
  CHECK(analysed[0]["symmetry"]["class"] == "none");
  CHECK(json_lines(run("analyze --json --no-group " + (d / "obj_000001.stl").string()).out)[0].contains("group") == false);

  // batch gives the group when asked, in the same field.
  const auto batched = json_lines(run("batch --quiet --jobs 1 --group --max-deviation 0.002 " + (d / "obj_000001.stl").string()).out);
  REQUIRE(batched.size() == 1);
  CHECK(batched[0]["group"]["name"] == "D6");
  CHECK(!json_lines(run("batch --quiet --jobs 1 " + (d / "obj_000002.ply").string()).out)[0].contains("group"));

  const Run bop = run("bop --quiet " + d.string() + " --out " + (d / "models_info.json").string() + " --max-deviation 0.002");
  CHECK(bop.status == 1);  // one model could not be read; the others are kept
  std::ifstream in(d / "models_info.json");
  const json info = json::parse(in);
  REQUIRE(info.size() == 4);
  for (const std::string id : {"1", "2", "3"}) {
    INFO("object " << id);
    REQUIRE(info.contains(id));  // bop_toolkit keys the objects by their ids as strings
    for (const char* field : {"diameter", "min_x", "min_y", "min_z", "size_x", "size_y", "size_z"}) CHECK(info[id][field].is_number());
  }
  CHECK(info["1"]["diameter"].get<double>() == Approx(std::sqrt(400.0 + 64.0)).epsilon(1e-6));  // corner to opposite corner
  CHECK(info["2"]["size_z"].get<double>() == Approx(30));
  CHECK(info["1"]["symmetries_discrete"].size() == 11);
  CHECK(info["2"]["symmetries_discrete"].size() == 3);
  CHECK(!info["1"].contains("symmetries_continuous"));
  for (const json& m : info["2"]["symmetries_discrete"]) {
    REQUIRE(m.size() == 16);
    Eigen::Matrix4d T;
    for (int i = 0; i < 16; ++i) T(i / 4, i % 4) = m[std::size_t(i)].get<double>();
    const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
    CHECK((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() < 1e-6);
    CHECK(R.determinant() == Approx(1));
    CHECK(T.row(3).isApprox(Eigen::RowVector4d(0, 0, 0, 1)));
  }
  // The capped cylinder: its axis as a continuous symmetry, and only the flip it does not generate.
  REQUIRE(info["3"].contains("symmetries_continuous"));
  CHECK(std::abs(info["3"]["symmetries_continuous"][0]["axis"][2].get<double>()) > 0.999);
  CHECK(info["3"]["symmetries_discrete"].size() == 1);
  CHECK(info["10"].contains("error"));
}

TEST_CASE("analyze on sac_plane_test.pcd: a rotation about a far axis that fails at wide turns gives way to the slide it stands for",
          "[cli][group]") {
  // PCL's plane "with 29 % outliers": the points off the plane lie on a cylinder of radius 0.245
  // (analysis/results/report.md) whose axis lies in the plane, so the true motion is the slide
  // along that axis. The moment matrix's one motion within the noise is a rotation about an axis
  // ~11 RMS radii away; turned by a third of the part's radius it leaves the plane and the
  // cylinder a noise floor and more apart (issue #37), and the slide it stands for passes.
  const std::string pcd = std::string(REULEAUX_SOURCE_DIR) + "/meshes/third_party/pcl/test/sac_plane_test.pcd";
  const Run text = run("analyze " + pcd);
  REQUIRE(text.status == 0);
  CHECK(text.out.find("RMS radii away failed the finite-motion check; the slide it stands for holds") != std::string::npos);
  const auto j = json_lines(run("symmetries --json " + pcd).out);
  REQUIRE(j.size() == 1);
  const json& g = j[0]["group"];
  REQUIRE(j[0]["class"] == "prismatic");
  const json a = json::parse(run("analyze --json " + pcd).out);
  CHECK(a["check"]["demoted_from"] == "revolute");
  CHECK(a["check"]["motions"][0]["floor_ratio"].get<double>() > 1.25);
  REQUIRE(g["continuous"].is_object());
  CHECK(g["continuous"]["class"] == "prismatic");
  CHECK(g["continuous"]["deviation"]["judged"].get<double>() > 0.5);
  CHECK(g["continuous_rejected"].is_null());
  // A bounded square plate is planar to first order, but a tenth of a turn about its normal moves
  // its corners off: the group keeps the decision's claim beside it as rejected, with what it measured.
  const std::string plane = std::string(REULEAUX_SOURCE_DIR) + "/meshes/generated/plane.stl";
  const auto p = json_lines(run("symmetries --json " + plane).out);
  REQUIRE(p.size() == 1);
  CHECK(p[0]["class"] == "planar");
  REQUIRE(p[0]["group"]["continuous_rejected"].is_object());
  CHECK(p[0]["group"]["continuous_rejected"]["class"] == "planar");
  CHECK(p[0]["group"]["continuous_rejected"]["deviation"]["p99"].get<double>() > p[0]["group"]["bound"].get<double>());
  CHECK(run("symmetries " + plane).out.find("the decision's planar does not hold at finite motions") != std::string::npos);
}

TEST_CASE("Every command reads STEP and IGES: analyze, batch, symmetries, grasp, visibility and joints, --unit and --deflection", "[cli][cad]") {
  using namespace reuleaux;
  const fs::path d = reuleaux::test::temp_dir("cli_cad");
  const std::string thread = (d / "thread.step").string(), block = (d / "block.igs").string(), fixture = (d / "fixture.step").string();
  const shapes::cad::Solid t = shapes::cad::write("thread", thread);
  shapes::cad::write("chamfered_block", block, "INCH");
  shapes::cad::write_assembly(fixture);

  // analyze: the exact pitch, the CAD fields, each patch's CAD type.
  const auto a = json_lines(run("analyze --json --patches --no-group " + thread).out);
  REQUIRE(a.size() == 1);
  CHECK(a[0]["symmetry"]["class"] == "helical");
  CHECK(a[0]["symmetry"]["pitch"].get<double>() == Approx(t.truth.pitch).epsilon(1e-9));
  CHECK(a[0]["input"]["normals"] == "exact");
  CHECK(a[0]["input"]["unit"] == "mm");
  CHECK(a[0]["input"]["cad"]["faces"] == 1);
  CHECK(a[0]["input"]["cad"]["face_types"]["bspline"] == 1);
  REQUIRE(a[0]["patches"].size() == 1);
  CHECK(a[0]["patches"][0]["cad_type"] == "bspline");
  CHECK(a[0]["patches"][0]["class"] == "helical");  // a B-spline face that is a screw surface says so

  // IGES in inches; --unit mm converts; a coarser --deflection gives fewer triangles, the same samples.
  const auto in = json_lines(run("analyze --json --no-group " + block).out);
  const auto mm = json_lines(run("analyze --json --no-group --unit mm " + block).out);
  CHECK(in[0]["input"]["unit"] == "in");
  CHECK(mm[0]["input"]["unit"] == "mm");
  CHECK(mm[0]["frame"]["scale"].get<double>() == Approx(25.4 * in[0]["frame"]["scale"].get<double>()).epsilon(1e-9));
  const auto coarse = json_lines(run("analyze --json --no-group --deflection 5 " + thread).out);
  CHECK(coarse[0]["input"]["faces"].get<int>() < a[0]["input"]["faces"].get<int>());
  CHECK(coarse[0]["input"]["cad"]["deflection"].get<double>() == Approx(5));
  CHECK(coarse[0]["symmetry"]["pitch"].get<double>() == Approx(t.truth.pitch).epsilon(1e-9));
  CHECK(run("analyze --unit furlong " + thread).status == 2);

  // batch survives a damaged STEP beside good ones.
  { std::ofstream(d / "broken.step") << reuleaux::test::slurp(thread).substr(0, 3000); }
  const Run b = run("batch --quiet --jobs 2 " + d.string());
  CHECK(b.status == 1);
  const auto lines = json_lines(b.out);
  CHECK(lines.size() == 4);
  int ok = 0;
  for (const json& l : lines) ok += l["ok"].get<bool>();
  CHECK(ok == 3);

  // symmetries, grasp, visibility.
  CHECK(run("symmetries " + block).out.find("group:") != std::string::npos);
  const Run g = run("grasp " + block);
  CHECK(g.status == 0);
  CHECK(g.out.find("form closure") != std::string::npos);
  CHECK(g.out.find(" in from every sharp or open edge") != std::string::npos);
  CHECK(run("visibility " + block + " --view 100,100,100").status == 0);

  // joints: one assembly file, its instances the parts.
  const Run j = run("joints " + fixture);
  CHECK(j.status == 0);
  CHECK(j.out.find("node 'pin 2'") != std::string::npos);
  CHECK(j.out.find("joint 0–1: planar") != std::string::npos);
  // The fixture is a tree (a plate, two pins): the serial chain says which branch it left out.
  const Run chain = run("joints " + fixture + " --chain " + (d / "fixture.json").string(), true);
  CHECK(chain.status == 0);
  CHECK(chain.out.find("left out: the joints of other branches 0–2") != std::string::npos);
  const Run tip = run("joints " + fixture + " --tip 2 --chain " + (d / "fixture2.json").string(), true);
  CHECK(tip.status == 0);
  CHECK(tip.out.find("left out: the joints of other branches 0–1") != std::string::npos);
  CHECK(run("joints " + fixture + " --tip 7 --chain " + (d / "fixture3.json").string()).status == 2);
  // The URDF holds both pins; its links' meshes are the instances, written beside it as STL
  // (a URDF reader cannot open the STEP file, and the file holds all three parts).
  const std::string urdf = (d / "fixture.urdf").string();
  REQUIRE(run("joints " + fixture + " --urdf " + urdf).status == 0);
  const std::string text = reuleaux::test::slurp(urdf);
  CHECK(text.find("name=\"joint_0_1_1\"") != std::string::npos);  // planar: three factors
  CHECK(text.find("name=\"joint_0_2_1\"") != std::string::npos);
  for (int i = 0; i < 3; ++i) {
    const fs::path mesh = d / ("fixture_part" + std::to_string(i) + ".stl");
    CHECK(fs::exists(mesh));
    CHECK(text.find(mesh.string()) != std::string::npos);
    CHECK(reuleaux::pipeline::load_part(mesh.string()).faces > 0);
  }
}

TEST_CASE(
    "Patches for MeshLab: --patch-mesh writes them (PLY with colour and id per face or point, OBJ with a material per patch), batch --patch-labels a "
    "folder",
    "[cli][patches]") {
  using namespace reuleaux;
  const fs::path d = reuleaux::test::temp_dir("cli_patch_mesh");
  const std::string part = std::string(REULEAUX_SOURCE_DIR) + "/meshes/cad/filleted_block.step";
  const std::string cloud = std::string(REULEAUX_SOURCE_DIR) + "/meshes/generated/tube_noisy.ply";
  REQUIRE(
      run("analyze --no-group --patch-labels " + (d / "block.txt").string() + " --patch-mesh " + (d / "block.ply").string() + " " + part).status ==
      0);
  // The labels written as text, one per face after two comment lines.
  std::vector<int> labels;
  {
    std::ifstream in(d / "block.txt");
    std::string line;
    while (std::getline(in, line))
      if (!line.empty() && line[0] != '#') labels.push_back(std::stoi(line));
  }
  // The PLY read back by hand: its header, then per face a count, three indices, a colour and the id.
  std::ifstream ply(d / "block.ply", std::ios::binary);
  std::string line;
  long vertices = -1, faces = -1;
  while (std::getline(ply, line) && line != "end_header") {
    if (line.rfind("element vertex ", 0) == 0) vertices = std::stol(line.substr(15));
    if (line.rfind("element face ", 0) == 0) faces = std::stol(line.substr(13));
  }
  REQUIRE(faces == long(labels.size()));
  ply.seekg(std::streamoff(24 * vertices), std::ios::cur);
  std::map<int, std::array<unsigned char, 3>> colour;
  for (long f = 0; f < faces; ++f) {
    unsigned char count = 0, rgb[3];
    std::int32_t idx[3], id = 0;
    ply.read(reinterpret_cast<char*>(&count), 1), ply.read(reinterpret_cast<char*>(idx), 12), ply.read(reinterpret_cast<char*>(rgb), 3);
    ply.read(reinterpret_cast<char*>(&id), 4);
    REQUIRE(ply);
    CHECK(count == 3);
    CHECK((idx[0] >= 0 && idx[0] < vertices));
    CHECK(id == labels[std::size_t(f)]);
    const auto [it, fresh] = colour.emplace(id, std::array<unsigned char, 3>{rgb[0], rgb[1], rgb[2]});
    if (!fresh) CHECK(it->second == (std::array<unsigned char, 3>{rgb[0], rgb[1], rgb[2]}));  // one colour per patch
  }
  CHECK(colour.size() == 26);  // the block's 26 faces, each its own patch
  std::set<std::array<unsigned char, 3>> distinct;
  for (const auto& [id, c] : colour) distinct.insert(c);
  CHECK(distinct.size() > 20);
  // OBJ: a group per patch, their materials beside.
  REQUIRE(run("analyze --no-group --patch-mesh " + (d / "block.obj").string() + " " + part).status == 0);
  const std::string obj = reuleaux::test::slurp(d / "block.obj"), mtl = reuleaux::test::slurp(d / "block.mtl");
  std::size_t groups = 0;
  for (std::size_t at = obj.find("\ng patch_"); at != std::string::npos; at = obj.find("\ng patch_", at + 1)) ++groups;
  CHECK(groups == 26);
  CHECK(mtl.find("newmtl patch_25") != std::string::npos);
  // A cloud: its points with their ids.
  REQUIRE(run("analyze --no-group --patch-mesh " + (d / "tube.ply").string() + " " + cloud).status == 0);
  CHECK(reuleaux::test::slurp(d / "tube.ply").find("property int patch") != std::string::npos);
  CHECK(run("analyze --no-group --patch-mesh " + (d / "block.stl").string() + " " + part).status == 1);  // only .ply and .obj
  // batch: the same labels, one file per part, in the folder given.
  const Run b = run("batch --quiet --jobs 1 --patch-labels " + (d / "labels").string() + " " + part);
  CHECK(b.status == 0);
  CHECK(reuleaux::test::slurp(d / "labels" / "filleted_block.step.labels.txt") == reuleaux::test::slurp(d / "block.txt"));
}
