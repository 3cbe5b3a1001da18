// End-to-end tests of `twmock run --shard K/N` and `twmock merge`: three
// shards merge into the bytes of a single run; a missing, duplicated or
// foreign shard is refused, naming it.
#include <catch2/catch.hpp>
#include <fstream>

#include "run_outputs.hpp"
#include "test_support.hpp"

using Catch::Matchers::Contains;
namespace fs = std::filesystem;
using twmock_test::shell;
using twmock_test::slurp;
using twmock_test::twmock;

TEST_CASE("three shards merge into the files of a single run; a missing or foreign shard is refused",
          "[cli][shard]") {
  twmock_test::ScratchDir dir("run-shards");
  // Every kind of output (maps, profiles, the PA scan, the cube, the radial
  // TW, the intrinsic analysis), 3 views: one group per shard.
  std::ofstream(dir / "c.yaml") << twmock_test::every_output_campaign;
  const std::string run = twmock() + " run " + (dir / "c.yaml").string() + " --quiet --threads 1" +
                          " --set 'view.phi_bar=[30, 45, 60]'";
  REQUIRE(shell(run + " --out " + (dir / "single").string(), dir) == 0);
  for (const char* k : {"1", "2", "3"})
    REQUIRE(shell(run + " --shard " + k + "/3 --out " + (dir / ("s" + std::string(k))).string(), dir) == 0);
  // A shard holds its journal, its resolved config and .twmock-shard, not the tables.
  CHECK(fs::exists(dir / "s2" / ".twmock-shard"));
  CHECK_FALSE(fs::exists(dir / "s2" / "results.csv"));
  CHECK_THAT(slurp(dir / "s2" / ".twmock-shard"), Contains("shard 2 3\nkind campaign\ngroups 1 2\n"));

  const std::string s1 = (dir / "s1").string(), s2 = (dir / "s2").string(), s3 = (dir / "s3").string();
  std::string err;
  REQUIRE(shell(twmock() + " merge " + (dir / "merged").string() + " " + s3 + " " + s1 + " " + s2, dir,
                &err) == 0);
  twmock_test::check_same_outputs(dir / "single", dir / "merged");

  // Refused, naming what is wrong, and nothing written.
  CHECK(shell(twmock() + " merge " + (dir / "m2").string() + " " + s1 + " " + s3, dir, &err) == 1);
  CHECK_THAT(err, Contains("shard 2/3 missing"));
  CHECK(shell(twmock() + " merge " + (dir / "m2").string() + " " + s1 + " " + s2 + " " + s2 + " " + s3, dir,
              &err) == 1);
  CHECK_THAT(err, Contains(s2 + " (shard 2/3) is given twice"));
  REQUIRE(shell(run + " --set view.incl=50 --shard 2/3 --out " + (dir / "other").string(), dir) == 0);
  CHECK(shell(twmock() + " merge " + (dir / "m2").string() + " " + s1 + " " + (dir / "other").string() + " " +
                  s3,
              dir, &err) == 1);
  CHECK_THAT(err, Contains((dir / "other").string() + " (shard 2/3) is a shard of another campaign"));
  CHECK(shell(twmock() + " merge " + (dir / "m2").string() + " " + s1 + " " + (dir / "single").string(), dir,
              &err) == 1);
  CHECK_THAT(err, Contains((dir / "single" / ".twmock-shard").string() + ": missing"));
  CHECK_FALSE(fs::exists(dir / "m2"));

  // A shard's journal is its own: a --resume as another shard is refused.
  CHECK(shell(run + " --shard 1/3 --resume --out " + s2, dir, &err) == 1);
  CHECK_THAT(err, Contains("different config"));
  CHECK(shell(run + " --shard 4/3 --out " + (dir / "x").string(), dir, &err) == 1);
  CHECK_THAT(err, Contains("--shard 4/3: expected K/N with 1 <= K <= N"));
}
