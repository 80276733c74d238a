// The grasp stage as users call it (pipeline::grasp_part, issue #32 item 3): given contacts must
// touch the part; fingers keep off edges; the result does not depend on how the faces are wound;
// and a surface that cannot hold the part says which motion escapes.
#include <catch2/catch.hpp>

#include <reuleaux/io/write.hpp>
#include <reuleaux/pipeline/grasp_part.hpp>
#include <reuleaux/report/grasp_report.hpp>
#include <reuleaux/shapes/shapes.hpp>

#include "support.hpp"

#include <filesystem>

using namespace reuleaux;

namespace {

pipeline::Result analysed(const TriangleMesh& mesh, const std::string& name) {
  const std::filesystem::path dir = test::temp_dir("grasp_request");
  const std::string file = (dir / name).string();
  io::write_obj(file, mesh);
  pipeline::Result r = pipeline::run_pipeline(file, pipeline::PipelineOptions{});
  REQUIRE(r.ok());
  return r;
}

/// Distance from a point on the surface of the axis-aligned box of half-sizes h (centred at the
/// origin) to the nearest of its edges: on the face |x| = hx the edges are at |y| = hy, |z| = hz.
double box_edge_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& h) {
  double best = 1e300;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(std::abs(p(k)) - h(k)) > 1e-6) continue;  // not on a face normal to axis k
    for (int j = 0; j < 3; ++j)
      if (j != k) best = std::min(best, h(j) - std::abs(p(j)));
  }
  return best;
}

}  // namespace

TEST_CASE("grasp: given contacts off the part are refused, contacts on it are rated", "[grasp]") {
  const shapes::Shape box = shapes::make("box");
  const pipeline::Result r = analysed(box.mesh, "box.obj");
  pipeline::GraspRequest q;
  const pipeline::GraspRun found = pipeline::grasp_part(r, q);
  REQUIRE(found.grasp.found);
  pipeline::GraspRequest rate;
  rate.contacts = found.grasp.contacts;
  CHECK(pipeline::grasp_part(r, rate).grasp.found);  // the same contacts, rated: on the part
  // The same contacts three sizes away: rated "form closure" before, they are not on the part.
  const double size = r.analysis->moments.frame.scale;
  for (Contact& c : rate.contacts) c.point += Eigen::Vector3d(3 * size, 0, 0);
  CHECK_THROWS_WITH(pipeline::grasp_part(r, rate), Catch::Contains("is not on the part"));
}

TEST_CASE("grasp: fingers keep the edge clearance from every edge of a box, and say where they may go", "[grasp]") {
  const shapes::Shape box = shapes::make("box");
  const pipeline::Result r = analysed(box.mesh, "box.obj");
  const Eigen::Vector3d h = (r.part->mesh.vertices.rowwise().maxCoeff() - r.part->mesh.vertices.rowwise().minCoeff()) / 2;
  REQUIRE(r.part->mesh.vertices.rowwise().mean().norm() < 1e-9);  // centred, axis-aligned
  for (double clearance : {0.03, 0.1}) {
    pipeline::GraspRequest q;
    q.edge_clearance = clearance;
    q.refine = false;  // the refinement walks the surface; the clearance is the synthesis's
    const pipeline::GraspRun run = pipeline::grasp_part(r, q);
    REQUIRE(run.grasp.found);
    const double d = clearance * r.analysis->moments.frame.scale;
    for (const Contact& c : run.grasp.contacts) CHECK(box_edge_distance(c.point, h) >= d - 1e-12);
    // The allowed share of the surface, against the closed form: each face loses a band of
    // width d along its border.
    double allowed = 0, total = 0;
    for (int k = 0; k < 3; ++k) {
      const int i = (k + 1) % 3, j = (k + 2) % 3;
      allowed += 2 * 4 * (h(i) - d) * (h(j) - d), total += 2 * 4 * h(i) * h(j);
    }
    CHECK(run.grasp.allowed_area_fraction == Approx(allowed / total).epsilon(0.05));
  }
  // Without a clearance, the old behaviour: fingers may sit on edges (5 of 7 did on this box).
  pipeline::GraspRequest anywhere;
  anywhere.edge_clearance = 0;
  CHECK(pipeline::grasp_part(r, anywhere).grasp.allowed_area_fraction == 1);
}

TEST_CASE("grasp: a box wound inside out gets the very same grasp", "[grasp]") {
  const shapes::Shape box = shapes::make("box");
  TriangleMesh inside_out = box.mesh;
  for (Eigen::Index f = 0; f < inside_out.faces.cols(); ++f) std::swap(inside_out.faces(1, f), inside_out.faces(2, f));
  const pipeline::Result a = analysed(box.mesh, "box.obj"), b = analysed(inside_out, "box_inside_out.obj");
  CHECK(b.part->faces_flipped == std::size_t(box.mesh.faces.cols()));  // the loader turned every face
  const pipeline::GraspRun ga = pipeline::grasp_part(a, {}), gb = pipeline::grasp_part(b, {});
  REQUIRE(ga.grasp.found);
  REQUIRE(gb.grasp.found);
  CHECK(gb.grasp.quality.epsilon == Approx(ga.grasp.quality.epsilon).epsilon(1e-9));  // 0.138 against 0.125 before
  for (std::size_t i = 0; i < ga.grasp.contacts.size(); ++i) CHECK((ga.grasp.contacts[i].point - gb.grasp.contacts[i].point).norm() < 1e-9);
}

TEST_CASE("grasp: a surface that cannot hold the part says which motion escapes", "[grasp]") {
  const shapes::Shape box = shapes::make("box");
  const pipeline::Result r = analysed(box.mesh, "box.obj");
  // Every face but the top one excluded: pushing down alone, fingers leave three motions free.
  pipeline::GraspRequest q;
  const double top = r.part->mesh.vertices.row(2).maxCoeff();
  q.excluded_boxes.push_back(Eigen::AlignedBox3d(Eigen::Vector3d::Constant(-1e3), Eigen::Vector3d(1e3, 1e3, top - 1e-6)));
  const pipeline::GraspRun run = pipeline::grasp_part(r, q);
  CHECK_FALSE(run.grasp.found);
  CHECK_THAT(run.grasp.reason, Catch::Contains("cannot hold it"));
  CHECK_THAT(run.grasp.reason, !Catch::Contains("try more"));
  const report::GraspOutcome o = report::grasp_report(r, q, run);
  CHECK_THAT(o.text, Catch::Contains("every contact lets the part move with the twist"));
  CHECK_THAT(o.text, Catch::Contains("fingers may go on"));
  // The escape really is allowed by every contact: w · s ≥ 0 for each (frictionless fingers push).
  const Twist<double>& e = run.certificate.escape;
  for (const Contact& c : run.grasp.contacts) {
    const Eigen::Vector3d velocity = e.v() + e.omega().cross(c.point);
    CHECK(c.normal.dot(velocity) >= -1e-9 * (velocity.norm() + 1));
  }
}
