// Bad input: each problem is one InputError line naming the file and the
// problem (dataset or block, value, index); never a crash or a hang.
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <limits>

#include "mock/snapshot_io.hpp"
#include "test_snapshot_writers.hpp"
#include "test_support.hpp"
#include "twcore/error.hpp"

using Catch::Contains;
using namespace mock;
namespace fs = std::filesystem;

namespace {

void overwrite(const fs::path& file, std::uint64_t offset, const void* bytes, std::size_t n) {
  std::fstream f(file, std::ios::binary | std::ios::in | std::ios::out);
  f.seekp(static_cast<std::streamoff>(offset));
  f.write(static_cast<const char*>(bytes), static_cast<std::streamsize>(n));
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const twcore::InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

}  // namespace

TEST_CASE("nonexistent paths, empty files and unknown formats", "[snapshot][input]") {
  twmock_test::ScratchDir dir("snap-err-basic");
  CHECK_THROWS_AS(read_snapshot(dir / "nope.hdf5"), twcore::InputError);
  CHECK_THROWS_WITH(read_snapshot(dir / "nope.hdf5"), Contains("nope.hdf5") && Contains("no such file"));
  CHECK_THROWS_WITH(read_snapshot(dir.path()), Contains("not a regular file"));
  { std::ofstream f(dir / "empty.dat"); }
  CHECK_THROWS_WITH(read_snapshot(dir / "empty.dat"), Contains("empty.dat") && Contains("empty file"));
  {
    std::ofstream f(dir / "blob.bin", std::ios::binary);
    const unsigned char b[16] = {0xde, 0xad, 0xbe, 0xef, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11};
    f.write(reinterpret_cast<const char*>(b), sizeof b);
  }
  CHECK_THROWS_WITH(read_snapshot(dir / "blob.bin"),
                    Contains("blob.bin") && Contains("unknown snapshot format") && Contains("de ad be ef"));
  CHECK_THROWS_AS(parse_snapshot_format("fits"), twcore::ConfigError);
  CHECK_THROWS_WITH(parse_snapshot_format("fits"),
                    Contains("'fits'") && Contains("auto, hdf5, gadget, ascii"));
  CHECK(parse_snapshot_format("Gadget2") == SnapshotFormat::gadget2);  // aliases, in any case
  CHECK(parse_snapshot_format("H5") == SnapshotFormat::hdf5);
  CHECK(std::string(to_string(SnapshotFormat::gadget2)) == "gadget");  // the name configs write
  // A forced format that does not match the content.
  SnapshotReadOptions o;
  o.format = SnapshotFormat::gadget2;
  CHECK_THROWS_WITH(read_snapshot(dir / "blob.bin", o),
                    Contains("blob.bin") && Contains("first record marker"));
  o.format = SnapshotFormat::hdf5;
  CHECK_THROWS_WITH(read_snapshot(dir / "blob.bin", o),
                    Contains("blob.bin") && Contains("cannot open as HDF5"));
}

TEST_CASE("Gadget-2: truncated files, marker mismatches, wrong block sizes, missing MASS",
          "[snapshot][gadget2][input]") {
  twmock_test::ScratchDir dir("snap-err-gadget2");
  const ParticleSet p = twmock_test::make_particles({0, 0, 10, 0, 5}, 3);
  const auto file = dir / "snap";
  const bool format2 = GENERATE(false, true);
  CAPTURE(format2);
  twmock_test::Gadget2Spec spec;
  spec.format2 = format2;
  twmock_test::write_gadget2(p, file, spec);
  const std::uint64_t label = format2 ? 16 : 0;                  // the label record before each block
  const std::uint64_t pos_marker = label + 4 + 256 + 4 + label;  // leading marker of POS
  const std::uint64_t pos_bytes = 15 * 12;

  SECTION("truncated in the middle of the VEL block") {
    fs::resize_file(file, fs::file_size(file) - 200);
    CHECK_THROWS_WITH(read_snapshot(file), Contains(file.string()) && Contains("truncated file") &&
                                               Contains("runs past the end of the file"));
  }
  SECTION("trailing record marker of POS differs from the leading one") {
    const std::uint32_t bad = 999;
    overwrite(file, pos_marker + 4 + pos_bytes, &bad, 4);
    CHECK_THROWS_WITH(read_snapshot(file), Contains("block POS") && Contains("record marker mismatch") &&
                                               Contains("leading 180, trailing 999"));
  }
  SECTION("header says more particles than the blocks hold") {
    const std::int32_t n2 = 11;
    overwrite(file, label + 4 + 8, &n2, 4);       // NumPart_ThisFile[2]
    overwrite(file, label + 4 + 96 + 8, &n2, 4);  // NumPart_Total[2]
    CHECK_THROWS_WITH(read_snapshot(file),
                      Contains("block POS: 180 bytes") && Contains("expected 192 (float) or 384 (double)"));
  }
  SECTION("a type with MassTable = 0 but no MASS block") {
    twmock_test::Gadget2Spec s2 = spec;
    s2.omit_mass_block = true;
    twmock_test::write_gadget2(p, file, s2);
    CHECK_THROWS_WITH(read_snapshot(file), Contains("missing block MASS") && Contains("15 particles"));
  }
  SECTION("a negative mass") {
    const float m = -3.0f;
    // MASS data start after HEAD, POS, VEL, ID; the 4th mass is particle 3.
    const std::uint64_t mass_data = 5 * label + (8 + 256) + 2 * (8 + pos_bytes) + (8 + 60) + 4;
    overwrite(file, mass_data + 3 * 4, &m, 4);
    CHECK_THROWS_WITH(read_snapshot(file),
                      Contains("block MASS") && Contains("negative mass -3") && Contains("index 3"));
  }
  SECTION("a NaN position") {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    overwrite(file, pos_marker + 4 + 12 * 7 + 4, &nan, 4);  // particle 7, y
    CHECK_THROWS_WITH(read_snapshot(file), Contains("block POS") && Contains("non-finite value nan") &&
                                               Contains("index 7 (component 1)"));
  }
  SECTION("no particles of the chosen type") {
    SnapshotReadOptions o;
    o.types = {3};
    CHECK_THROWS_WITH(read_snapshot(file, o),
                      Contains("no particles of type 3") && Contains("the file has type 2: 10, type 4: 5"));
  }
  SECTION("a missing file of a multi-file set") {
    twmock_test::Gadget2Spec s3 = spec;
    s3.num_files = 2;
    twmock_test::write_gadget2(p, dir / "multi", s3);
    fs::remove(dir / "multi.1");
    CHECK_THROWS_WITH(read_snapshot(dir / "multi"), Contains("multi.1") && Contains("missing file 1 of the 2"));
  }
}

TEST_CASE("HDF5: missing datasets, wrong shapes, truncation, NaN/Inf, negative masses, empty selections",
          "[snapshot][hdf5][input]") {
  twmock_test::ScratchDir dir("snap-err-hdf5");
  const ParticleSet p = twmock_test::make_particles({0, 20, 12}, 4);
  const auto file = dir / "snap.hdf5";

  SECTION("missing Velocities") {
    twmock_test::Hdf5Spec spec;
    spec.skip_datasets = {"PartType2/Velocities"};
    twmock_test::write_hdf5_styled(p, file, spec);
    CHECK_THROWS_WITH(read_snapshot(file),
                      Contains("snap.hdf5") && Contains("missing dataset PartType2/Velocities"));
  }
  SECTION("missing Masses with MassTable = 0") {
    twmock_test::Hdf5Spec spec;
    spec.skip_datasets = {"PartType2/Masses"};
    twmock_test::write_hdf5_styled(p, file, spec);
    CHECK_THROWS_WITH(read_snapshot(file),
                      Contains("missing dataset PartType2/Masses and Header/MassTable[2] = 0"));
  }
  SECTION("a truncated file") {
    write_snapshot_hdf5(p, file);
    fs::resize_file(file, fs::file_size(file) / 2);
    CHECK_THROWS_WITH(read_snapshot(file),
                      Contains("snap.hdf5") && (Contains("cannot open as HDF5") || Contains("read failed")));
  }
  SECTION("zero particles of the default types, and more than one other type") {
    // A single non-default type is used (test_snapshot_type_rule.cpp); two are ambiguous.
    const ParticleSet gas_dm = twmock_test::make_particles({5, 20}, 4);
    write_snapshot_hdf5(gas_dm, file);
    CHECK_THROWS_WITH(read_snapshot(file), Contains("no particles of the default types 2, 3, 4") &&
                                               Contains("the file has type 0: 5, type 1: 20"));
  }
  SECTION("bad values: NaN, Inf, negative mass (with their index)") {
    ParticleSet bad = p;
    std::size_t k = 0, target = 0;  // the 6th type-2 particle
    for (std::size_t i = 0; i < bad.size(); ++i)
      if (bad.type[i] == 2 && k++ == 5) target = i;
    SECTION("NaN velocity") {
      bad.vy[target] = std::numeric_limits<float>::quiet_NaN();
      write_snapshot_hdf5(bad, file);
      CHECK_THROWS_WITH(read_snapshot(file), Contains("PartType2/Velocities") &&
                                                 Contains("non-finite value nan") &&
                                                 Contains("index 5 (component 1)"));
    }
    SECTION("Inf position") {
      bad.x[target] = std::numeric_limits<float>::infinity();
      write_snapshot_hdf5(bad, file);
      CHECK_THROWS_WITH(read_snapshot(file), Contains("PartType2/Coordinates") &&
                                                 Contains("non-finite value inf") &&
                                                 Contains("index 5 (component 0)"));
    }
    SECTION("negative mass") {
      bad.mass[target] = -1.0e5f;
      write_snapshot_hdf5(bad, file);
      CHECK_THROWS_WITH(read_snapshot(file), Contains("PartType2/Masses") &&
                                                 Contains("negative mass -100000") && Contains("index 5"));
    }
  }
  SECTION("header counts disagree with the dataset") {
    twmock_test::Hdf5Spec spec;
    spec.npart_this_file = std::array<int, 6>{0, 20, 13, 0, 0, 0};
    twmock_test::write_hdf5_styled(p, file, spec);
    SnapshotReadOptions o;
    o.types = {2};
    const std::string m = message_of([&] { read_snapshot(file, o); });
    CHECK_THAT(m, Contains("the 1 file(s) hold 13 particles of type 2 but Header/NumPart_Total says 12"));
  }
}

TEST_CASE("ASCII: wrong column counts, non-numbers, NaN, negative masses, bad headers",
          "[snapshot][ascii][input]") {
  twmock_test::ScratchDir dir("snap-err-ascii");
  const auto file = dir / "p.txt";
  const auto write = [&](const std::string& text) {
    std::ofstream f(file);
    f << text;
  };
  write("1 2 3 4 5 6 7\n1 2 3 4 5 6\n");
  CHECK_THROWS_WITH(read_snapshot(file), Contains("p.txt: line 2: 6 columns: expected 7"));
  write("# c\n1 2 3 4 5 6 7\n1 2 x 4 5 6 7\n");
  CHECK_THROWS_WITH(read_snapshot(file), Contains("line 3: column z: 'x' is not a number"));
  write("1 2 3 4 5 6 7\n1 2 3 nan 5 6 7\n");
  CHECK_THROWS_WITH(read_snapshot(file), Contains("line 2: column vx: non-finite value nan (particle 1)"));
  write("1 2 3 4 5 6 -7\n");
  CHECK_THROWS_WITH(read_snapshot(file), Contains("line 1: negative mass -7 (particle 0)"));
  write("x y z vx vy vz weight\n1 2 3 4 5 6 7\n");
  CHECK_THROWS_WITH(read_snapshot(file), Contains("line 1: header column 'weight'"));
  write("# only comments\n\n");
  CHECK_THROWS_WITH(read_snapshot(file), Contains("no particle lines"));
  write("1 2 3 4 5 6 7 2.5\n");
  CHECK_THROWS_WITH(read_snapshot(file), Contains("line 1: type 2.5: expected an integer"));
  write("1 2 3 4 5 6 7\n");
  SnapshotReadOptions o;
  o.types = {4};
  CHECK_THROWS_WITH(read_snapshot(file, o), Contains("no type column, so every particle is type 2"));
}

TEST_CASE("read options are checked", "[snapshot][input]") {
  SnapshotReadOptions o;
  o.units.length_kpc = -1.0;
  CHECK_THROWS_WITH(o.validate(), Contains("units.length_kpc = -1: must be finite and > 0"));
  o = {};
  o.hubble_param = 0.0;
  CHECK_THROWS_AS(o.validate(), twcore::ConfigError);
  o = {};
  o.types = {300};
  CHECK_THROWS_WITH(o.validate(), Contains("300"));
  o = {};
  o.chunk_particles = 0;
  CHECK_THROWS_AS(o.validate(), twcore::ConfigError);
}
