// The results store and its content hash: SHA-256 against the standard's own examples and
// coreutils' sha256sum; the SQLite store against what was put, under concurrent writers, with
// names that are not UTF-8, and read-only for conditions.
#include <reuleaux/pipeline/pipeline.hpp>
#include <reuleaux/report/format.hpp>
#include <reuleaux/report/report.hpp>
#include <reuleaux/store/sha256.hpp>
#include <reuleaux/util/text.hpp>
#include <reuleaux/store/store.hpp>

#include "support.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <sys/wait.h>
#include <unistd.h>

using namespace reuleaux;
using nlohmann::json;

TEST_CASE("SHA-256 gives the digests of the FIPS 180-4 examples and of sha256sum", "[store]") {
  // FIPS 180-4 appendix examples (csrc.nist.gov "SHA256.pdf", "SHA2_Additional.pdf").
  CHECK(store::sha256_hex("") == "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  CHECK(store::sha256_hex("abc") == "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  CHECK(store::sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq") ==
        "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  const std::string million(1000000, 'a');
  CHECK(store::sha256_hex(million) == "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");

  // Fed in random pieces (across block and padding boundaries) it must not change.
  test::Rng rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    std::string message(std::size_t(rng.uniform(0, 300)), '\0');
    for (char& c : message) c = char(rng.uniform(0, 256));
    store::Sha256 h;
    for (std::size_t at = 0; at < message.size();) {
      const std::size_t piece = std::min(message.size() - at, std::size_t(rng.uniform(0, 70)));
      h.update(message.data() + at, piece);
      at += piece;
    }
    CHECK(h.hex() == store::sha256_hex(message));
  }

  // Files, against coreutils.
  for (const char* name : {"box.off", "thread.obj", "sphere_noisy.pcd"}) {
    const std::string path = std::string(REULEAUX_SOURCE_DIR) + "/meshes/generated/" + name;
    std::FILE* p = popen(("sha256sum '" + path + "'").c_str(), "r");
    REQUIRE(p);
    char digest[65] = {};
    REQUIRE(std::fread(digest, 1, 64, p) == 64);
    pclose(p);
    CHECK(store::sha256_of_file(path).value_or("") == digest);
  }
  CHECK_FALSE(store::sha256_of_file("/nonexistent/file.stl"));
}

TEST_CASE("shards split paths deterministically and evenly and parse_shard names its mistakes", "[store]") {
  std::map<unsigned, int> count;
  for (int i = 0; i < 4000; ++i) {
    const std::string path = "scans/part_" + std::to_string(i) + ".pcd";
    const unsigned s = store::shard_of(path, 4);
    REQUIRE(s < 4);
    CHECK(store::shard_of(path, 4) == s);
    ++count[s];
  }
  for (const auto& [s, n] : count) CHECK(std::abs(n - 1000) < 120);  // binomial sd ≈ 27
  // The shard is the first 8 bytes of SHA-256 of the path, as the header promises.
  CHECK(store::shard_of("abc", 1000003) == unsigned(0xba7816bf8f01cfeaULL % 1000003));
  CHECK(store::parse_shard("3/4") == std::pair<unsigned, unsigned>(3, 4));
  CHECK_THROWS_WITH(store::parse_shard("4/4"), Catch::Contains("below N"));
  CHECK_THROWS_WITH(store::parse_shard("1-4"), Catch::Contains("I/N"));
  CHECK_THROWS(store::parse_shard("0/0"));
  CHECK_THROWS(store::parse_shard("-1/4"));
}

namespace {

/// A real result object, of a bundled part, and its row.
json analysed(const std::string& name) {
  const pipeline::PipelineOptions options;
  const pipeline::Result r = pipeline::run_pipeline(std::string(REULEAUX_SOURCE_DIR) + "/meshes/generated/" + name, options);
  return report::to_json(r);
}

}  // namespace

TEST_CASE("an SQLite store gives back the rows put into it and finds them by path and by content", "[store]") {
  const auto dir = test::temp_dir("store_roundtrip");
  const std::string db_path = (dir / "results.sqlite").string();
  const json thread = analysed("thread.obj");
  const std::string sha = store::sha256_of_file(thread["file"].get<std::string>()).value();
  {
    const auto db = store::open(db_path, store::Access::write);
    const store::Row row = store::row_of(thread, sha);
    CHECK(row.pair_class == "helical");
    CHECK(row.dof == 1);
    CHECK(row.pitch == thread["symmetry"]["pitch"].get<double>());
    CHECK(std::isnan(row.radius));
    db->put(row);
    db->put(row);  // the same file again replaces its row
    // A failure: no class, no numbers.
    db->put(store::row_of(analysed("does_not_exist.stl"), ""));
    // A name that is not UTF-8 keeps its exact bytes.
    json odd = thread;
    odd["file"] = std::string("parts/\xff\xfe-odd.obj");
    db->put(store::row_of(odd, sha));
  }
  const auto db = store::open(db_path, store::Access::read);
  std::vector<store::Row> all;
  db->each("", true, [&](store::Row&& r) { all.push_back(std::move(r)); });
  REQUIRE(all.size() == 3);

  const auto back = db->by_path(thread["file"].get<std::string>());
  REQUIRE(back);
  CHECK(back->sha256 == sha);
  CHECK(back->size == thread["file_size"].get<std::uint64_t>());
  CHECK(back->mtime == thread["file_mtime"].get<std::int64_t>());
  CHECK(back->pitch == thread["symmetry"]["pitch"].get<double>());  // all 17 digits
  CHECK(back->margin == thread["symmetry"]["margin"].get<double>());
  CHECK(json::parse(back->json) == json::parse(report::json_line(thread)));
  CHECK(back->grippable == (thread["grippable"].get<bool>() ? 1 : 0));

  const auto odd = db->by_path(std::string("parts/\xff\xfe-odd.obj"));
  REQUIRE(odd);
  CHECK(odd->path() == std::string("parts/\xff\xfe-odd.obj"));
  CHECK_FALSE(odd->file_bytes.empty());
  CHECK(util::valid_utf8(odd->file));

  const auto by_content = db->by_hash(sha);
  REQUIRE(by_content);
  CHECK(by_content->ok);
  CHECK_FALSE(db->by_hash(std::string(64, '0')));

  int helical = 0, failed = 0;
  db->each("class = 'helical' and margin > 0", false, [&](store::Row&& r) { helical += r.json.empty(); });
  db->each("not ok", false, [&](store::Row&& r) { failed += r.pair_class.empty() && !r.error.empty() && std::isnan(r.margin); });
  CHECK(helical == 2);
  CHECK(failed == 1);

  // Read-only: a condition can neither write nor add a statement.
  CHECK_THROWS_WITH(db->each("1; DELETE FROM results", false, [](store::Row&&) {}), Catch::Contains("syntax error"));
  CHECK_THROWS_WITH(db->each("1) ORDER BY file; DELETE FROM results; SELECT * FROM results WHERE (1", false, [](store::Row&&) {}),
                    Catch::Contains("one condition"));
  CHECK_THROWS(db->each("(DELETE FROM results) IS NULL", false, [](store::Row&&) {}));
  CHECK_THROWS_WITH(db->each("no_such_column = 1", false, [](store::Row&&) {}), Catch::Contains("no_such_column"));
  std::size_t after = 0;
  db->each("", false, [&](store::Row&&) { ++after; });
  CHECK(after == 3);

  // A copy filed under another path keeps the analysis and takes the new identity.
  const store::Row copy = store::row_for_path(*back, "elsewhere/renamed.obj", 7, 8);
  const json cj = json::parse(copy.json);
  CHECK(cj["file"] == "elsewhere/renamed.obj");
  CHECK(cj["file_size"] == 7);
  CHECK(cj["symmetry"] == thread["symmetry"]);
  CHECK(cj["timing_ms"] == thread["timing_ms"]);

  CHECK_THROWS_WITH(store::open((dir / "missing.sqlite").string(), store::Access::read), Catch::Contains("cannot open"));
  CHECK_THROWS_WITH(store::open((dir / "no_folder" / "x.sqlite").string(), store::Access::write), Catch::Contains("cannot open"));
  // Not a store: a mesh file.
  CHECK_THROWS(store::open(std::string(REULEAUX_SOURCE_DIR) + "/meshes/generated/box.off", store::Access::write));
}

TEST_CASE("processes writing one SQLite store at once lose and duplicate nothing", "[store]") {
  const auto dir = test::temp_dir("store_concurrent");
  const std::string db_path = (dir / "results.sqlite").string();
  const json base = analysed("box.off");
  constexpr int writers = 4, each = 150;
  std::vector<pid_t> children;
  for (int w = 0; w < writers; ++w) {
    const pid_t pid = fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {
      int status = 0;
      try {
        const auto db = store::open(db_path, store::Access::write);  // every process creates the table if missing
        for (int i = 0; i < each; ++i) {
          json j = base;
          j["file"] = "w" + std::to_string(w) + "/part_" + std::to_string(i) + ".off";
          // Every writer also writes the shared names: conflicts resolve to one row each.
          db->put(store::row_of(j, std::to_string(w)));
          if (i % 10 == 0) {
            j["file"] = "shared/part_" + std::to_string(i) + ".off";
            db->put(store::row_of(j, std::to_string(w)));
          }
        }
      } catch (const std::exception& e) {
        std::fprintf(stderr, "writer %d: %s\n", w, e.what());
        status = 1;
      }
      _exit(status);
    }
    children.push_back(pid);
  }
  for (pid_t pid : children) {
    int status = 0;
    waitpid(pid, &status, 0);
    CHECK((WIFEXITED(status) && WEXITSTATUS(status) == 0));
  }
  const auto db = store::open(db_path, store::Access::read);
  std::set<std::string> files;
  std::size_t rows = 0;
  db->each("", true, [&](store::Row&& r) {
    ++rows;
    files.insert(r.file);
    CHECK(json::parse(r.json)["file"] == r.file);
  });
  CHECK(rows == std::size_t(writers * each + each / 10));
  CHECK(files.size() == rows);
}
