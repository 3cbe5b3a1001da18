// The default type selection (docs/SNAPSHOTS.md, "Type selection"): types 2,
// 3, 4 when the file has any of them; otherwise the file's only type, said
// in SnapshotInfo::selection_note; otherwise an error naming the types.
#include <catch2/catch.hpp>

#include "mock/snapshot_io.hpp"
#include "test_snapshot_writers.hpp"
#include "test_support.hpp"

using Catch::Matchers::Contains;
using mock::ParticleSet;
using mock::read_snapshot;
using mock::SnapshotInfo;

namespace {

// Every particle of p, in the file's order for a single type.
void check_all_read(const ParticleSet& got, const ParticleSet& want) {
  REQUIRE(got.size() == want.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    CHECK(got.x[i] == want.x[i]);
    CHECK(got.vy[i] == want.vy[i]);
    CHECK(got.type[i] == want.type[i]);
  }
}

}  // namespace

TEST_CASE("a file holding a single non-default type is read whole, and says so", "[snapshot][types]") {
  twmock_test::ScratchDir dir("type-rule");
  // Type 1 only: a disk in a rigid halo stored as PartType1.
  const ParticleSet p = twmock_test::make_particles({0, 40}, 7);
  SECTION("HDF5") {
    const auto file = dir / "disk.hdf5";
    mock::write_snapshot_hdf5(p, file);
    SnapshotInfo info;
    check_all_read(read_snapshot(file, {}, &info), p);
    CHECK(info.types == std::vector<int>{1});
    CHECK_THAT(info.selection_note, Contains("disk.hdf5") && Contains("no particles of the default types") &&
                                        Contains("type 1: 40") && Contains("used"));
    // The header-only read picks the same type.
    CHECK(mock::read_snapshot_info(file).types == std::vector<int>{1});
  }
  SECTION("Gadget-2 binary") {
    const auto file = dir / "disk_000";
    twmock_test::write_gadget2(p, file, {});
    SnapshotInfo info;
    check_all_read(read_snapshot(file, {}, &info), p);
    CHECK(info.types == std::vector<int>{1});
    CHECK_FALSE(info.selection_note.empty());
  }
  SECTION("ASCII with a type column (the reader filters while it streams)") {
    const auto file = dir / "disk.txt";
    twmock_test::AsciiSpec spec;
    spec.type_column = true;
    twmock_test::write_ascii(p, file, spec);
    SnapshotInfo info;
    const ParticleSet got = read_snapshot(file, {}, &info);
    REQUIRE(got.size() == p.size());
    CHECK(got.type[0] == 1);
    CHECK(info.types == std::vector<int>{1});
    CHECK_FALSE(info.selection_note.empty());
  }
}

TEST_CASE("the default types win over a lone other type, and asking still means asking",
          "[snapshot][types]") {
  twmock_test::ScratchDir dir("type-rule-2");
  const auto file = dir / "snap.hdf5";
  SECTION("types 1 and 2: only 2 is read, no note") {
    const ParticleSet p = twmock_test::make_particles({0, 30, 10}, 8);
    mock::write_snapshot_hdf5(p, file);
    SnapshotInfo info;
    CHECK(read_snapshot(file, {}, &info).size() == 10);
    CHECK(info.types == std::vector<int>{2});
    CHECK(info.selection_note.empty());
  }
  SECTION("an explicit selection of a missing type is an error, even for a single-type file") {
    mock::write_snapshot_hdf5(twmock_test::make_particles({0, 30}, 9), file);
    mock::SnapshotReadOptions o;
    o.types = {2};
    CHECK_THROWS_WITH(read_snapshot(file, o), Contains("no particles of type 2") && Contains("type 1: 30"));
  }
}
