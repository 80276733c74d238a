// The schema's one reader (report::summary_of) against the object report::to_json writes, and on
// failures and malformed objects, which it must read without throwing.
#include <catch2/catch.hpp>

#include <reuleaux/pipeline/pipeline.hpp>
#include <reuleaux/report/report.hpp>
#include <reuleaux/report/schema.hpp>
#include <reuleaux/util/text.hpp>

#include "support.hpp"

using namespace reuleaux;
using nlohmann::json;

TEST_CASE("summary_of reads what to_json wrote: class, dof, margin, pitch, axis and grippability", "[report][schema]") {
  const pipeline::Result r = pipeline::run_pipeline(std::string(REULEAUX_SOURCE_DIR) + "/meshes/generated/thread.obj", pipeline::PipelineOptions{});
  REQUIRE(r.ok());
  const json j = report::to_json(r);
  const report::AnalysisSummary s = report::summary_of(j);
  const Symmetry& y = r.analysis->symmetry();
  CHECK(s.ok);
  CHECK(s.schema == report::kAnalysisSchema);
  CHECK(s.pair_class == "helical");
  CHECK(s.dof == y.dof());
  REQUIRE(s.pitch);
  CHECK(*s.pitch == Approx(y.pitch));
  REQUIRE(s.axis_direction);
  for (int k = 0; k < 3; ++k) CHECK((*s.axis_direction)[std::size_t(k)] == Approx(y.axis_direction(k)).margin(1e-12));
  CHECK(s.margin);
  REQUIRE(s.grippable);
  CHECK(*s.grippable == r.analysis->grippable());
  CHECK(s.path == r.file);
}

TEST_CASE("summary_of reads failures and malformed objects without throwing", "[report][schema]") {
  pipeline::Result failed;
  failed.file = "missing.stl";
  failed.error = "missing.stl: no such file";
  const report::AnalysisSummary f = report::summary_of(report::to_json(failed));
  CHECK_FALSE(f.ok);
  CHECK(f.error == failed.error);
  CHECK(f.pair_class.empty());
  CHECK_FALSE(f.dof);
  for (const char* text : {"{}", "[]", "{\"symmetry\": 3}", "{\"symmetry\": {\"class\": 1}}", "{\"symmetry\": {\"axis\": {\"point\": [1]}}}",
                           "{\"ok\": \"yes\", \"grippable\": 2}"}) {
    INFO(text);
    report::AnalysisSummary s;
    CHECK_NOTHROW(s = report::summary_of(json::parse(text)));
    CHECK_FALSE(s.ok);
  }
  // A name that is not UTF-8 comes back as its exact bytes.
  json odd = json::object();
  report::set_file_fields(odd, std::string("caf\xe9.stl"), report::FileIdentity{});
  CHECK(report::summary_of(odd).path == std::string("caf\xe9.stl"));
}

TEST_CASE("util::replaced replaces every occurrence, in turn, and terminates when the new text holds the old", "[report][schema]") {
  CHECK(util::replaced("a (option x) and (option x)", {{"option x", "--x"}}) == "a (--x) and (--x)");
  CHECK(util::replaced("option x", {{"option x", "option x option x"}}) == "option x option x");  // no endless loop
  CHECK(util::replaced("ab", {{"a", "b"}, {"b", "c"}}) == "cc");                                  // the pairs in turn
  CHECK(util::replaced("abc", {{"", "z"}}) == "abc");
}
