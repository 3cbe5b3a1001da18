// Hostile Gadget-2 binary and ASCII snapshots, read by `twmock info`.
// Gadget-2 files are laid out byte by byte from the Gadget-2 user guide
// (Springel 2005, Sect. 6.4 "Format of output files": Fortran records, the
// 256-byte header io_header with npart[6], mass[6], time, redshift, flags,
// npartTotal[6], ..., NumFiles at byte 124, BoxSize, Omega0, OmegaLambda,
// HubbleParam at 152, npartTotalHighWord[6] at 168), each with one field
// made wrong.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <limits>

#include "hostile_support.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using hostile::check_rejected;

namespace {

constexpr int n_particles = 200;

template <class T>
void put(std::string& s, std::size_t offset, T v) {
  std::memcpy(s.data() + offset, &v, sizeof v);
}
template <class T>
void append(std::string& s, T v) {
  s.append(reinterpret_cast<const char*>(&v), sizeof v);
}
// A Fortran record: length, bytes, length.
std::string record(const std::string& body) {
  std::string r;
  append(r, static_cast<std::uint32_t>(body.size()));
  r += body;
  append(r, static_cast<std::uint32_t>(body.size()));
  return r;
}

// The parts of a format-1 file, editable before they are joined.
struct Gadget2 {
  std::string head = std::string(256, '\0');
  std::string pos, vel, ids, mass;
  Gadget2() {
    put<std::int32_t>(head, 8, n_particles);     // npart[2]
    put<std::uint32_t>(head, 104, n_particles);  // npartTotal[2]
    put<std::int32_t>(head, 124, 1);             // NumFiles
    put<double>(head, 152, 1.0);                 // HubbleParam
    for (int i = 0; i < n_particles; ++i) {
      const float r = 0.5f + 5.0f * i / n_particles, phi = 2.4f * i;
      for (const float v : {r * std::cos(phi), r * std::sin(phi), 0.01f * (i % 5)}) append(pos, v);
      for (const float v : {-200.0f * std::sin(phi), 200.0f * std::cos(phi), 0.0f}) append(vel, v);
      append(ids, static_cast<std::uint32_t>(i));
      append(mass, 1.0e-4f);
    }
  }
  std::string bytes() const { return record(head) + record(pos) + record(vel) + record(ids) + record(mass); }
};

struct Case {
  const char* what;
  std::function<std::string()> bytes;
  std::vector<std::string> message;
  const char* name = "snap";
};

std::string edited(const std::function<void(Gadget2&)>& edit) {
  Gadget2 g;
  edit(g);
  return g.bytes();
}

}  // namespace

TEST_CASE("hostile Gadget-2 snapshots are refused with one line naming the file and the block",
          "[hostile][gadget2]") {
  const double qnan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<Case> cases = {
      {"NumFiles = 2e9 (the file list once took GBs before any file was opened)",
       [] { return edited([](Gadget2& g) { put<std::int32_t>(g.head, 124, 2000000000); }); },
       {"snap.0: block HEAD: NumFiles = 2000000000: expected at most 100000"},
       "snap.0"},
      {"NumFiles = 3 with only file 0 present",
       [] { return edited([](Gadget2& g) { put<std::int32_t>(g.head, 124, 3); }); },
       {"snap.1: missing file 1 of the 3"},
       "snap.0"},
      {"NumFiles = 2 and a name without .<k>, totals larger than this file",
       [] {
         return edited([](Gadget2& g) {
           put<std::int32_t>(g.head, 124, 2);
           put<std::uint32_t>(g.head, 104, 2 * n_particles);
         });
       },
       {"NumFiles = 2 but the name does not end in .<k>"}},
      {"a negative particle count",
       [] { return edited([](Gadget2& g) { put<std::int32_t>(g.head, 8, -3); }); },
       {"NumPart_ThisFile[2] = -3: expected >= 0"}},
      {"a count of 2^31-1 with a block of 200 particles",
       [] {
         return edited([](Gadget2& g) {
           put<std::int32_t>(g.head, 8, 2147483647);
           put<std::uint32_t>(g.head, 104, 2147483647u);
         });
       },
       {"block POS: 2400 bytes: expected 25769803764 (float) or 51539607528 (double)"}},
      {"HubbleParam = NaN (once taken as 1)",
       [qnan] { return edited([qnan](Gadget2& g) { put<double>(g.head, 152, qnan); }); },
       {"block HEAD: HubbleParam = nan: expected a finite number"}},
      {"Time = -inf",
       [] {
         return edited([](Gadget2& g) { put<double>(g.head, 72, -std::numeric_limits<double>::infinity()); });
       },
       {"block HEAD: Time = -inf: expected a finite number"}},
      {"MassTable[2] = NaN",
       [qnan] { return edited([qnan](Gadget2& g) { put<double>(g.head, 40, qnan); }); },
       {"MassTable[2] = nan: expected a finite mass >= 0"}},
      {"MassTable[2] = -1",
       [] { return edited([](Gadget2& g) { put<double>(g.head, 40, -1.0); }); },
       {"MassTable[2] = -1: expected a finite mass >= 0"}},
      {"a record marker of 4 GB",
       [] {
         std::string b = Gadget2().bytes();
         put<std::uint32_t>(b, 264, 0xffffffffu);
         return b;
       },
       {"block POS at offset 264: record of 4294967295 bytes runs past the end of the file"}},
      {"leading and trailing markers that disagree",
       [] {
         std::string b = Gadget2().bytes();
         put<std::uint32_t>(b, 264 + 4 + 2400, 999u);
         return b;
       },
       {"block POS at offset 264: record marker mismatch: leading 2400, trailing 999"}},
      {"a file cut inside the header",
       [] { return Gadget2().bytes().substr(0, 100); },
       {"record of 256 bytes runs past the end of the file (100 bytes)"}},
      {"a file cut inside VEL",
       [] { return Gadget2().bytes().substr(0, 3000); },
       {"truncated file: block VEL"}},
      {"no MASS block while MassTable[2] = 0",
       [] {
         Gadget2 g;
         return record(g.head) + record(g.pos) + record(g.vel) + record(g.ids);
       },
       {"missing block MASS"}},
      {"a NaN position",
       [qnan] {
         return edited([qnan](Gadget2& g) { put<float>(g.pos, 12 * 7 + 4, static_cast<float>(qnan)); });
       },
       {"block POS: non-finite value nan at index 7 (component 1)"}},
      {"a negative mass",
       [] { return edited([](Gadget2& g) { put<float>(g.mass, 4 * 9, -5.0f); }); },
       {"block MASS: negative mass -5 at index 9"}},
      {"format 2 with a first label other than HEAD",
       [] {
         std::string b;
         append(b, std::uint32_t{8});
         b += "POS ";
         append(b, std::uint32_t{264});
         append(b, std::uint32_t{8});
         return b + Gadget2().bytes();
       },
       {"snap: unknown snapshot format (first bytes 08 00 00 00 50 4f 53 20)"}},
      {"format 2 with a label record whose trailing marker is wrong",
       [] {
         std::string b;
         append(b, std::uint32_t{8});
         b += "HEAD";
         append(b, std::uint32_t{264});
         append(b, std::uint32_t{7});
         return b + Gadget2().bytes();
       },
       {"label record at offset 0: record marker mismatch: leading 8, trailing 7"}},
  };
  twmock_test::ScratchDir dir("hostile-gadget2");
  for (const Case& c : cases) {
    INFO(c.what);
    const fs::path file = dir / c.name;
    hostile::write_file(file, c.bytes());
    check_rejected(hostile::run({"info", file.string()}, dir.path()), c.message);
    fs::remove(file);
  }
  // The unedited file is read: the base of every case is sound.
  hostile::write_file(dir / "good", Gadget2().bytes());
  const hostile::Outcome ok = hostile::run({"info", "good"}, dir.path());
  hostile::check_clean(ok);
  CHECK(ok.exit_code == 0);
  CHECK_THAT(ok.out, Catch::Matchers::Contains("type 2 (disk): 200"));
}

TEST_CASE("hostile ASCII snapshots are refused with one line naming the file, the line and the column",
          "[hostile][ascii]") {
  const std::string good_line = "1.0 2.0 0.1 -10 20 0 1e6\n";
  const std::vector<Case> cases = {
      {"a 1 MB file of one line (once 1.2 GB for 100 MB)",
       [] { return std::string(1 << 20, '1'); },
       {"p.txt: line 1: longer than 4096 characters"},
       "p.txt"},
      {"a 100 kB line of separators and one-character fields",
       [] {
         std::string s;
         for (int i = 0; i < 50000; ++i) s += "1 ";
         return s + "\n";
       },
       {"p.txt: line 1: longer than 4096 characters"},
       "p.txt"},
      {"six columns",
       [] { return std::string("1 2 3 4 5 6\n"); },
       {"p.txt: line 1: 6 columns: expected 7"},
       "p.txt"},
      {"ten columns",
       [] { return std::string("1 2 3 4 5 6 7 8 9 10\n"); },
       {"p.txt: line 1: 10 columns"},
       "p.txt"},
      {"a line with fewer columns than the first",
       [good_line] { return good_line + good_line + "1 2 3\n"; },
       {"p.txt: line 3: 3 columns: expected 7"},
       "p.txt"},
      {"a header with an unknown column",
       [] { return std::string("x y z vx vy vz weight\n1 2 3 4 5 6 7\n"); },
       {"p.txt: line 1: header column 'weight'"},
       "p.txt"},
      {"a header naming x twice",
       [] { return std::string("x x z vx vy vz m\n1 2 3 4 5 6 7\n"); },
       {"p.txt: line 1: header column 'x'"},
       "p.txt"},
      {"a word among the numbers",
       [good_line] { return good_line + "1 2 abc 4 5 6 7\n"; },
       {"p.txt: line 2: column z: 'abc' is not a number"},
       "p.txt"},
      {"1e400 (once \"'1e400' is not a number\")",
       [good_line] { return good_line + "1e400 2 3 4 5 6 7\n"; },
       {"p.txt: line 2: column x: '1e400' is outside the range of a double"},
       "p.txt"},
      {"nan",
       [good_line] { return good_line + "1 nan 3 4 5 6 7\n"; },
       {"p.txt: line 2: column y: non-finite value nan"},
       "p.txt"},
      {"-inf",
       [good_line] { return good_line + "1 2 3 -inf 5 6 7\n"; },
       {"p.txt: line 2: column vx: non-finite value -inf"},
       "p.txt"},
      {"a negative mass",
       [good_line] { return good_line + "1 2 3 4 5 6 -7\n"; },
       {"p.txt: line 2: negative mass -7"},
       "p.txt"},
      {"a type of 3.5",
       [] { return std::string("1 2 3 4 5 6 7 3.5\n"); },
       {"p.txt: line 1: type 3.5: expected an integer in [0, 255]"},
       "p.txt"},
      {"a type of 300",
       [] { return std::string("1 2 3 4 5 6 7 300\n"); },
       {"p.txt: line 1: type 300: expected an integer in [0, 255]"},
       "p.txt"},
      {"a position of 1e39 kpc",
       [good_line] { return good_line + "1e39 2 3 4 5 6 7\n"; },
       {"p.txt: line 2: column x: value 1e+39 is out of float range"},
       "p.txt"},
      {"only comments",
       [] { return std::string("# nothing\n\n# here\n"); },
       {"p.txt: no particle lines"},
       "p.txt"},
      {"binary garbage",
       [] { return std::string("\x01\x02\x03\x04garbage\x7f\xfe\xff\x00", 16); },
       {"p.txt: unknown snapshot format (first bytes 01 02 03 04"},
       "p.txt"},
      {"an empty file", [] { return std::string(); }, {"p.txt: empty file"}, "p.txt"},
  };
  twmock_test::ScratchDir dir("hostile-ascii");
  for (const Case& c : cases) {
    INFO(c.what);
    const fs::path file = dir / c.name;
    hostile::write_file(file, c.bytes());
    check_rejected(hostile::run({"info", file.string()}, dir.path()), c.message);
    fs::remove(file);
  }
  // A directory and a missing path.
  check_rejected(hostile::run({"info", dir.path().string()}, dir.path()), {"not a regular file"});
  check_rejected(hostile::run({"info", "nope.txt"}, dir.path()), {"nope.txt: no such file"});
}
