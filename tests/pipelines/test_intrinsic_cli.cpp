// End-to-end tests of `twmock intrinsic` (and of `info` and `run` with the
// intrinsic truth) on snapshots this project did not write: Gadget-4 HDF5
// and Gadget-2 binary files whose disk is PartType1 only (a disk in a rigid
// halo), laid out here from the codes' documentation, not by our writer.
//   Gadget-4: the user guide, "Snapshot file format", HDF5: groups Header
//     (NumPart_ThisFile, NumPart_Total, MassTable, Time, Redshift, BoxSize,
//     NumFilesPerSnapshot), Parameters (UnitLength_in_cm, UnitMass_in_g,
//     UnitVelocity_in_cm_per_s, HubbleParam) and PartTypeN with
//     Coordinates, Velocities, ParticleIDs (Masses only for a zero
//     MassTable entry), each dataset carrying a_scaling, h_scaling,
//     length_scaling, mass_scaling, velocity_scaling and to_cgs.
//   Gadget-2: the user guide (Springel 2005), Sect. 6.1 and Table 4: Fortran
//     records of a 256-byte header (int npart[6]; double mass[6], time,
//     redshift; int flag_sfr, flag_feedback; unsigned npartTotal[6]; int
//     flag_cooling, num_files; double BoxSize, Omega0, OmegaLambda,
//     HubbleParam; int flag_stellarage, flag_metals; unsigned
//     npartTotalHighWord[6]; int flag_entropy_instead_u; padding), then POS,
//     VEL (float x 3N), ID (int x N), and MASS only for types whose mass[] is 0.
#include <hdf5.h>
#include <sys/wait.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <numbers>
#include <regex>

#include "mock/galaxy_model.hpp"
#include "mock/snapshot_tools.hpp"
#include "test_support.hpp"
#include "twcore/units.hpp"

using Catch::Matchers::Contains;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;
namespace fs = std::filesystem;
using twcore::units::per_gyr_per_kms_per_kpc;

namespace {

int twmock(const std::string& args, const twmock_test::ScratchDir& dir, std::string& out, std::string& err) {
  const int status = std::system((twmock_test::twmock_executable().string() + " " + args + " > " +
                                  (dir / "stdout.txt").string() + " 2> " + (dir / "stderr.txt").string())
                                     .c_str());
  out = twmock_test::slurp(dir / "stdout.txt");
  err = twmock_test::slurp(dir / "stderr.txt");
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// The number after "key": in a JSON text (nullopt for null or absent).
std::optional<double> json_number(const std::string& text, const std::string& key) {
  const std::regex re("\"" + key + "\": ([-+0-9.eE]+)");
  std::smatch m;
  if (!std::regex_search(text, m, re)) return std::nullopt;
  return std::stod(m[1].str());
}

mock::ParticleSet disk(long long n, unsigned long long seed, double bar_amplitude = 0.6) {
  mock::GalaxyModelParams p;
  p.n_particles = n;
  p.seed = seed;
  p.bar_amplitude = bar_amplitude;
  return mock::GalaxyModel(p).sample();
}

// --- Gadget-4 HDF5, PartType1 only -------------------------------------------

void attr(hid_t obj, const char* name, hid_t type, const void* v, hsize_t n) {
  const hid_t space = n == 1 ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &n, nullptr);
  const hid_t a = H5Acreate2(obj, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(a, type, v);
  H5Aclose(a);
  H5Sclose(space);
}
void attr_d(hid_t obj, const char* name, double v) { attr(obj, name, H5T_NATIVE_DOUBLE, &v, 1); }

void dataset(hid_t group, const char* name, const std::vector<float>& v, hsize_t cols, double to_cgs,
             double a_scaling, double h_scaling, double length, double mass, double velocity) {
  const hsize_t dims[2] = {v.size() / cols, cols};
  const hid_t space = H5Screate_simple(cols == 1 ? 1 : 2, dims, nullptr);
  const hid_t d = H5Dcreate2(group, name, H5T_NATIVE_FLOAT, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  H5Dwrite(d, H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  attr_d(d, "to_cgs", to_cgs);
  attr_d(d, "a_scaling", a_scaling);
  attr_d(d, "h_scaling", h_scaling);
  attr_d(d, "length_scaling", length);
  attr_d(d, "mass_scaling", mass);
  attr_d(d, "velocity_scaling", velocity);
  H5Dclose(d);
  H5Sclose(space);
}

// Code units kpc/h, 1e10 Msun/h, km/s with h = 0.7; one mass in MassTable[1].
void write_gadget4_parttype1(const mock::ParticleSet& p, const fs::path& path, double time_code) {
  const double h = 0.7, kpc_cm = 3.0856775814913673e21, msun_g = 1.988409870698051e33;
  const hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  const hid_t hdr = H5Gcreate2(f, "Header", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  const long long n = static_cast<long long>(p.size());
  const long long npart[6] = {0, n, 0, 0, 0, 0};
  attr(hdr, "NumPart_ThisFile", H5T_NATIVE_LLONG, npart, 6);
  attr(hdr, "NumPart_Total", H5T_NATIVE_LLONG, npart, 6);
  const double mass_table[6] = {0.0, p.mass[0] * h / 1.0e10, 0.0, 0.0, 0.0, 0.0};
  attr(hdr, "MassTable", H5T_NATIVE_DOUBLE, mass_table, 6);
  attr_d(hdr, "Time", time_code);
  attr_d(hdr, "Redshift", 0.0);
  attr_d(hdr, "BoxSize", 0.0);
  const int nfiles = 1;
  attr(hdr, "NumFilesPerSnapshot", H5T_NATIVE_INT, &nfiles, 1);
  H5Gclose(hdr);
  const hid_t par = H5Gcreate2(f, "Parameters", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  attr_d(par, "UnitLength_in_cm", kpc_cm);
  attr_d(par, "UnitMass_in_g", 1.0e10 * msun_g);
  attr_d(par, "UnitVelocity_in_cm_per_s", 1.0e5);
  attr_d(par, "HubbleParam", h);
  H5Gclose(par);
  const hid_t g = H5Gcreate2(f, "PartType1", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  std::vector<float> pos, vel;
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (const float c : {p.x[i], p.y[i], p.z[i]}) pos.push_back(static_cast<float>(c * h));  // kpc/h
    for (const float c : {p.vx[i], p.vy[i], p.vz[i]}) vel.push_back(c);
  }
  dataset(g, "Coordinates", pos, 3, kpc_cm, 1.0, -1.0, 1.0, 0.0, 0.0);
  dataset(g, "Velocities", vel, 3, 1.0e5, 0.5, 0.0, 0.0, 0.0, 1.0);
  const hsize_t nid = p.size();
  const hid_t space = H5Screate_simple(1, &nid, nullptr);
  const hid_t d = H5Dcreate2(g, "ParticleIDs", H5T_NATIVE_UINT, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  std::vector<unsigned> id(p.size());
  for (std::size_t i = 0; i < id.size(); ++i) id[i] = static_cast<unsigned>(i + 1);
  H5Dwrite(d, H5T_NATIVE_UINT, H5S_ALL, H5S_ALL, H5P_DEFAULT, id.data());
  H5Dclose(d);
  H5Sclose(space);
  H5Gclose(g);
  H5Fclose(f);
}

// --- Gadget-2 binary (format 1), PartType1 only --------------------------------

class Record {
 public:
  explicit Record(std::ofstream& out) : out_(out) {}
  template <class T>
  void put(T v) {
    bytes_.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  void pad_to(std::size_t n) { bytes_.resize(n, '\0'); }
  ~Record() {
    const auto n = static_cast<std::uint32_t>(bytes_.size());
    out_.write(reinterpret_cast<const char*>(&n), 4);
    out_.write(bytes_.data(), static_cast<std::streamsize>(bytes_.size()));
    out_.write(reinterpret_cast<const char*>(&n), 4);
  }

 private:
  std::ofstream& out_;
  std::string bytes_;
};

// Gadget's default units with HubbleParam = 1: kpc, 1e10 Msun, km/s; Time in kpc / (km/s).
void write_gadget2_parttype1(const mock::ParticleSet& p, const fs::path& path, double time_code) {
  std::ofstream out(path, std::ios::binary);
  const auto n = static_cast<int>(p.size());
  {
    Record h(out);
    for (int t = 0; t < 6; ++t) h.put<int>(t == 1 ? n : 0);                        // npart
    for (int t = 0; t < 6; ++t) h.put<double>(t == 1 ? p.mass[0] / 1.0e10 : 0.0);  // mass
    h.put<double>(time_code);
    h.put<double>(0.0);                                                                   // redshift
    h.put<int>(0);                                                                        // flag_sfr
    h.put<int>(0);                                                                        // flag_feedback
    for (int t = 0; t < 6; ++t) h.put<unsigned>(t == 1 ? static_cast<unsigned>(n) : 0u);  // npartTotal
    h.put<int>(0);                                                                        // flag_cooling
    h.put<int>(1);                                                                        // num_files
    for (const double v : {0.0, 0.0, 0.0, 1.0})
      h.put<double>(v);                               // BoxSize, Omega0, OmegaLambda, HubbleParam
    h.put<int>(0);                                    // flag_stellarage
    h.put<int>(0);                                    // flag_metals
    for (int t = 0; t < 6; ++t) h.put<unsigned>(0u);  // npartTotalHighWord
    h.put<int>(0);                                    // flag_entropy_instead_u
    h.pad_to(256);
  }
  {
    Record r(out);
    for (std::size_t i = 0; i < p.size(); ++i)
      for (const float c : {p.x[i], p.y[i], p.z[i]}) r.put<float>(c);
  }
  {
    Record r(out);
    for (std::size_t i = 0; i < p.size(); ++i)
      for (const float c : {p.vx[i], p.vy[i], p.vz[i]}) r.put<float>(c);
  }
  {
    Record r(out);
    for (int i = 0; i < n; ++i) r.put<int>(i + 1);
  }
}

}  // namespace

TEST_CASE("twmock intrinsic on a Gadget-4 file whose disk is PartType1 only", "[cli][intrinsic]") {
  twmock_test::ScratchDir dir("intrinsic-g4");
  const mock::ParticleSet p = disk(200000, 21);
  const fs::path snap = dir / "snapshot_010.hdf5";
  // Time 2.4 Gyr in Gadget's unit (kpc/h)/(km/s), h = 0.7.
  write_gadget4_parttype1(p, snap, 2.4 * per_gyr_per_kms_per_kpc * 0.7);
  const fs::path out = dir / "out";
  std::string o, e;
  REQUIRE(twmock("intrinsic " + snap.string() + " --out " + out.string(), dir, o, e) == 0);
  INFO(o << e);
  // The single-type rule, said on stderr.
  CHECK_THAT(e, Contains("no particles of the default types") && Contains("type 1: 200000"));
  for (const char* f :
       {"intrinsic.json", "profiles.csv", "snapshots.csv", "omega_r.csv", "isophotes.csv", "face_on.csv"})
    CHECK(fs::exists(out / f));
  const std::string json = twmock_test::slurp(out / "intrinsic.json");
  // The header time in Gadget-4's units came out as 2.4 Gyr.
  CHECK_THAT(*json_number(json, "time_gyr"), WithinRel(2.4, 1e-9));
  // Omega_b = 36.3 by construction; with 2e5 particles the error is ~0.9%:
  // within 4 errors (and, the error being honest, within 4%).
  const double om = *json_number(json, "omega_p"), err = *json_number(json, "omega_p_err");
  CHECK(std::fabs(om - 36.3) < 4.0 * err);
  CHECK(err < 0.015 * 36.3);
  CHECK(json.find("\"omega_p_method\": \"single\"") != std::string::npos);
  CHECK(*json_number(json, "omega_p_single") == om);
  for (const char* k : {"phase", "a2_fraction", "contrast", "ellipse_max", "ellipse_min", "paper"})
    CHECK(json.find(std::string("\"") + k + "\": ") != std::string::npos);
  // Lengths in kpc, not kpc/h: the model's bar ends at 4.6 kpc.
  CHECK_THAT(*json_number(json, "ellipse_min"), WithinRel(4.6, 0.12));
  CHECK_THAT(*json_number(json, "re_kpc"), WithinRel(3.19, 0.02));
  CHECK_THAT(*json_number(json, "a2_max"), WithinAbs(0.3, 0.02));
  CHECK(json_number(json, "corotation_kpc"));
  CHECK(json_number(json, "rotation_rate"));
  CHECK_THAT(o, Contains("Omega_p") && Contains("bar half-length") && Contains("corotation"));
}

TEST_CASE("twmock info and run use a PartType1-only Gadget-4 file, with the intrinsic truth",
          "[cli][intrinsic][run]") {
  twmock_test::ScratchDir dir("intrinsic-g4-run");
  const fs::path snap = dir / "disk.hdf5";
  write_gadget4_parttype1(disk(200000, 22), snap, 0.0);
  std::string o, e;
  REQUIRE(twmock("info " + snap.string(), dir, o, e) == 0);
  CHECK_THAT(o, Contains("type 1 (dark matter): 200000  [selected]") && Contains("so that type is used"));
  std::ofstream(dir / "run.yaml") << "snapshot:\n  path: " << snap.string()
                                  << "\n  omega_true: intrinsic\n  re_kpc: intrinsic\n"
                                     "view: {phi_bar: 45, incl: 60}\n"
                                     "tw: {methods: [tw_average], bar_half_length_kpc: intrinsic, "
                                     "bar_ellipticity: intrinsic}\n";
  const fs::path out = dir / "out";
  REQUIRE(twmock("run " + (dir / "run.yaml").string() + " --out " + out.string() + " --quiet --fft-estimate",
                 dir, o, e) == 0);
  CHECK_THAT(e, Contains("so that type is used"));
  CHECK_THAT(twmock_test::slurp(out / "manifest.json"), Contains("first ellipticity maximum"));
  const std::string csv = twmock_test::slurp(out / "results.csv");
  INFO(csv);
  CHECK_THAT(csv, Contains("omega_true_source") && Contains("intrinsic:single"));
  const std::string manifest = twmock_test::slurp(out / "manifest.json");
  CHECK_THAT(manifest,
             Contains("\"truth\"") && Contains("intrinsic:consensus") && Contains("\"intrinsic/\""));
  bool found = false;
  for (const auto& d : fs::directory_iterator(out / "intrinsic"))
    found = found || fs::exists(d.path() / "intrinsic.json");
  CHECK(found);
}

TEST_CASE("twmock intrinsic on a Gadget-2 series: the bar angle against time, and a spectrogram",
          "[cli][intrinsic][series]") {
  twmock_test::ScratchDir dir("intrinsic-g2");
  const mock::ParticleSet p = disk(100000, 23);
  const double omega = 30.0, dt = 0.02;  // km/s/kpc, Gyr
  std::string names;
  for (int k = 0; k < 3; ++k) {
    mock::ParticleSet q = p;
    mock::rotate_about_z(q, omega * per_gyr_per_kms_per_kpc * dt * k);
    const fs::path f =
        dir / std::string("snap_00").append(std::to_string(k));  // (GCC 12: -Wrestrict on "literal" + s)
    write_gadget2_parttype1(q, f, (1.0 + dt * k) * per_gyr_per_kms_per_kpc);  // Time in kpc/(km/s)
    names.append(" ").append(f.string());
  }
  const fs::path out = dir / "out";
  std::string o, e;
  REQUIRE(twmock("intrinsic" + names + " --out " + out.string(), dir, o, e) == 0);
  INFO(o << e);
  const std::string json = twmock_test::slurp(out / "intrinsic.json");
  CHECK(json.find("\"omega_p_method\": \"series\"") != std::string::npos);
  // A rigid rotation of float positions: exact to ~1e-7 per angle over 0.6 rad turns.
  CHECK_THAT(*json_number(json, "omega_p"), WithinRel(omega, 1e-5));
  CHECK(fs::exists(out / "spectrogram.csv"));
  const std::string snaps = twmock_test::slurp(out / "snapshots.csv");
  CHECK_THAT(snaps, Contains("snap_000") && Contains("snap_002"));
  SECTION("out of time order: one line, no output") {
    const fs::path out2 = dir / "out2";
    CHECK(twmock("intrinsic " + (dir / "snap_001").string() + " " + (dir / "snap_000").string() + " --out " +
                     out2.string(),
                 dir, o, e) == 1);
    CHECK_THAT(e, Contains("out of time order") && Contains("snap_000"));
    CHECK(std::count(e.begin(), e.end(), '\n') == 1);
    CHECK_FALSE(fs::exists(out2));
  }
  SECTION("equal times") {
    CHECK(twmock("intrinsic " + (dir / "snap_001").string() + " " + (dir / "snap_001").string() + " --out " +
                     (dir / "out3").string(),
                 dir, o, e) == 1);
    CHECK_THAT(e, Contains("same time"));
    CHECK_FALSE(fs::exists(dir / "out3"));
  }
}

TEST_CASE("twmock intrinsic bad input: one line, exit 1, nothing written", "[cli][intrinsic][input]") {
  twmock_test::ScratchDir dir("intrinsic-bad");
  std::string o, e;
  const auto run = [&](const fs::path& snap, const std::string& extra) {
    const fs::path out = dir / "out";
    const int rc = twmock("intrinsic " + snap.string() + " --out " + out.string() + extra, dir, o, e);
    CHECK(rc == 1);
    CHECK(std::count(e.begin(), e.end(), '\n') == 1);
    CHECK_THAT(e, Contains("twmock: error: "));
    CHECK_FALSE(fs::exists(out));
  };
  const fs::path barred = dir / "barred";
  write_gadget2_parttype1(disk(50000, 24), barred, 0.0);
  SECTION("a single snapshot for the series method") {
    run(barred, " --method series");
    CHECK_THAT(e, Contains("needs at least 2 snapshots"));
  }
  SECTION("a disk with no bar") {
    const fs::path round = dir / "round";
    write_gadget2_parttype1(disk(50000, 25, 0.0), round, 0.0);
    run(round, "");
    CHECK_THAT(e, Contains("no bar") && Contains("min_a2"));
  }
  SECTION("a snapshot without velocities, for the single-snapshot method") {
    mock::ParticleSet still = disk(50000, 26);
    for (auto* v : {&still.vx, &still.vy, &still.vz}) std::fill(v->begin(), v->end(), 0.0f);
    const fs::path f = dir / "still";
    write_gadget2_parttype1(still, f, 0.0);
    run(f, "");
    CHECK_THAT(e, Contains("no velocities") && Contains("method"));
  }
  SECTION("an unknown method or criterion") {
    run(barred, " --method fourier");
    CHECK_THAT(e, Contains("fourier") && Contains("auto, series, single"));
    run(barred, " --bar-length longest");
    CHECK_THAT(e, Contains("longest"));
  }
}

TEST_CASE("a campaign on a disk with no bar: no intrinsic truth, and the rows say why",
          "[cli][intrinsic][run]") {
  twmock_test::ScratchDir dir("intrinsic-nobar-run");
  std::ofstream(dir / "run.yaml") << "model: {n_particles: 50000, bar_amplitude: 0}\n"
                                     "snapshot: {omega_true: intrinsic}\n"
                                     "view: {phi_bar: 45, incl: 60}\n"
                                     "tw: {methods: [tw_average], bar_half_length_kpc: intrinsic}\n";
  const fs::path out = dir / "out";
  std::string o, e;
  REQUIRE(twmock("run " + (dir / "run.yaml").string() + " --out " + out.string() + " --quiet --fft-estimate",
                 dir, o, e) == 0);
  const std::string csv = twmock_test::slurp(out / "results.csv");
  INFO(csv);
  // omega_true and rel_error empty, the source "intrinsic", the reason "no bar",
  // and the inner slits data-driven (bar_half_length_kpc 0).
  CHECK_THAT(csv, Contains(",,intrinsic,,") && Contains("no bar") && Contains("data-driven inner slits"));
  CHECK_THAT(csv, Contains(",0,"));
}

namespace {

// Adds Header/UnitTime as a variable-length UTF-8 string, as h5py writes a
// Python str (the shared Gadget-4 bar's converter does: "Gyr (attribute Time); ...").
void add_unit_time_string(const fs::path& path, const std::string& text) {
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  const hid_t hdr = H5Gopen2(f, "Header", H5P_DEFAULT);
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, H5T_VARIABLE);
  H5Tset_cset(type, H5T_CSET_UTF8);
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t a = H5Acreate2(hdr, "UnitTime", type, space, H5P_DEFAULT, H5P_DEFAULT);
  const char* p = text.c_str();
  H5Awrite(a, type, &p);
  H5Aclose(a);
  H5Sclose(space);
  H5Tclose(type);
  H5Gclose(hdr);
  H5Fclose(f);
}

// A series of the built-in galaxy turned rigidly at omega (km/s/kpc), at
// times t (in `unit` per Gyr: 1 for Gyr, 1000 for Myr), written with
// Header/Time in that unit and a UnitTime string saying so.
std::vector<fs::path> rigid_series(const twmock_test::ScratchDir& dir, const std::string& stem, double omega,
                                   const std::vector<double>& t_gyr, double per_gyr,
                                   const std::string& unit_text) {
  const mock::ParticleSet base = disk(60000, 31);
  std::vector<fs::path> files;
  for (std::size_t k = 0; k < t_gyr.size(); ++k) {
    mock::ParticleSet p = base;
    const double a = omega * per_gyr_per_kms_per_kpc * t_gyr[k], c = std::cos(a), s = std::sin(a);
    for (std::size_t i = 0; i < p.size(); ++i) {
      const float x = p.x[i], y = p.y[i], vx = p.vx[i], vy = p.vy[i];
      p.x[i] = static_cast<float>(c * x - s * y);
      p.y[i] = static_cast<float>(s * x + c * y);
      p.vx[i] = static_cast<float>(c * vx - s * vy);
      p.vy[i] = static_cast<float>(s * vx + c * vy);
    }
    files.push_back(dir / (stem + "_" + std::to_string(k) + ".hdf5"));
    write_gadget4_parttype1(p, files.back(), t_gyr[k] * per_gyr);
    if (!unit_text.empty()) add_unit_time_string(files.back(), unit_text);
  }
  return files;
}

std::string joined(const std::vector<fs::path>& files) {
  std::string s;
  for (const auto& f : files) {
    s += ' ';
    s += f.string();
  }
  return s;
}

}  // namespace

TEST_CASE("twmock intrinsic reads a series' time unit from its header, or from --time-unit",
          "[cli][intrinsic][time_unit]") {
  twmock_test::ScratchDir dir("intrinsic-time-unit");
  const std::vector<double> t = {1.50, 1.52, 1.54};
  std::string o, e;
  SECTION("Header/UnitTime 'Gyr (attribute Time); ...': the series' Omega is the rotation's") {
    const auto files =
        rigid_series(dir, "gyr", 36.3, t, 1.0, "Gyr (attribute Time); Time_internal in kpc/(km/s)");
    REQUIRE(twmock("intrinsic" + joined(files) + " --out " + (dir / "a").string(), dir, o, e) == 0);
    const std::string json = twmock_test::slurp(dir / "a" / "intrinsic.json");
    INFO(json);
    // A rigid rotation: the series gives its Omega to 1e-6 (docs/INTRINSIC.md); float positions, 1e-5.
    CHECK_THAT(*json_number(json, "omega_p_series"), WithinRel(36.3, 1e-5));
    CHECK_THAT(json, Contains("\"time_unit_source\": \"Header/UnitTime 'Gyr'\""));
    CHECK_THAT(*json_number(json, "time_gyr"), WithinRel(1.54, 1e-9));
    CHECK_THAT(json, Contains("\"series_single_disagree\": false"));
    // Read as Gadget's code unit instead ((kpc/h)/(km/s), h = 0.7): the times are
    // 0.9778 / 0.7 too large, Omega as much too small, and the two methods disagree.
    REQUIRE(twmock("intrinsic" + joined(files) + " --time-unit code --out " + (dir / "b").string(), dir, o,
                   e) == 0);
    const std::string code = twmock_test::slurp(dir / "b" / "intrinsic.json");
    CHECK_THAT(*json_number(code, "omega_p_series"), WithinRel(36.3 * 0.7 * per_gyr_per_kms_per_kpc, 1e-5));
    CHECK_THAT(code, Contains("\"series_single_disagree\": true"));
    CHECK_THAT(o, Contains("warning") && Contains("differ by") && Contains("--time-unit"));
  }
  SECTION("a header in Myr, and --time-unit naming it for a file that does not") {
    const auto files = rigid_series(dir, "myr", 36.3, t, 1000.0, "Myr");
    REQUIRE(twmock("intrinsic" + joined(files) + " --out " + (dir / "c").string(), dir, o, e) == 0);
    CHECK_THAT(*json_number(twmock_test::slurp(dir / "c" / "intrinsic.json"), "omega_p_series"),
               WithinRel(36.3, 1e-5));
    const auto bare = rigid_series(dir, "bare", 36.3, t, 1000.0, "");
    REQUIRE(twmock("intrinsic" + joined(bare) + " --time-unit Myr --out " + (dir / "d").string(), dir, o,
                   e) == 0);
    CHECK_THAT(*json_number(twmock_test::slurp(dir / "d" / "intrinsic.json"), "omega_p_series"),
               WithinRel(36.3, 1e-5));
  }
  SECTION("bad time units: one line, exit 1, nothing written") {
    const auto files = rigid_series(dir, "bad", 36.3, t, 1.0, "parsec");
    const fs::path out = dir / "never";
    CHECK(twmock("intrinsic" + joined(files) + " --out " + out.string(), dir, o, e) == 1);
    CHECK_THAT(e, Contains("bad_0.hdf5: Header/UnitTime = 'parsec'") && Contains("is not a time unit"));
    CHECK(std::count(e.begin(), e.end(), '\n') == 1);
    CHECK_FALSE(fs::exists(out));
    CHECK(twmock("intrinsic" + joined(files) + " --time-unit furlong --out " + out.string(), dir, o, e) == 1);
    CHECK_THAT(e, Contains("--time-unit = 'furlong': not a time unit"));
    CHECK(std::count(e.begin(), e.end(), '\n') == 1);
    CHECK_FALSE(fs::exists(out));
    // Times that do not increase, read from the headers.
    const auto back = rigid_series(dir, "back", 36.3, {1.54, 1.52, 1.50}, 1.0, "Gyr");
    CHECK(twmock("intrinsic" + joined(back) + " --out " + out.string(), dir, o, e) == 1);
    CHECK_THAT(e, Contains("out of time order"));
    CHECK(std::count(e.begin(), e.end(), '\n') == 1);
    CHECK_FALSE(fs::exists(out));
  }
}

namespace {

// Makes a Gadget-4 file of rigid_series() a comoving run's: Header/Time the
// scale factor a and Redshift 1/a - 1 (the user guide's "Snapshot file
// format": Time is the scale factor when comoving integration is on), and
// Parameters/ComovingIntegrationOn = 1 (the guide's parameter of that name,
// which Gadget-4 copies into the snapshot's Parameters group).
void make_comoving(const fs::path& path, double a) {
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  const hid_t hdr = H5Gopen2(f, "Header", H5P_DEFAULT);
  for (const auto& [name, v] : {std::pair<const char*, double>{"Time", a}, {"Redshift", 1.0 / a - 1.0}}) {
    const hid_t at = H5Aopen(hdr, name, H5P_DEFAULT);
    H5Awrite(at, H5T_NATIVE_DOUBLE, &v);
    H5Aclose(at);
  }
  H5Gclose(hdr);
  const hid_t par = H5Gopen2(f, "Parameters", H5P_DEFAULT);
  const int on = 1;
  attr(par, "ComovingIntegrationOn", H5T_NATIVE_INT, &on, 1);
  H5Gclose(par);
  H5Fclose(f);
}

}  // namespace

TEST_CASE("twmock intrinsic on cosmological snapshots: the header Time is a scale factor, not a time",
          "[cli][intrinsic][time_unit][input]") {
  twmock_test::ScratchDir dir("intrinsic-comoving");
  const std::vector<double> t = {1.50, 1.52, 1.54};
  const auto files = rigid_series(dir, "cosmo", 36.3, t, 1.0, "");
  // One a for all (a real series' grows): the physical radii then match
  // between files, so the rigid rotation is all that changes.
  for (const auto& f : files) make_comoving(f, 0.9);
  std::string o, e;
  const fs::path out = dir / "never";
  // A series: no unit turns a into a time; one line, exit 1, nothing written,
  // before any particle is read (the default cosmological type, stars, is absent).
  for (const std::string unit : {"", " --time-unit Gyr", " --time-unit code", " --time-unit-gyr 1"}) {
    CAPTURE(unit);
    CHECK(twmock("intrinsic" + joined(files) + unit + " --types 1 --out " + out.string(), dir, o, e) == 1);
    CHECK_THAT(e, Contains("cosmo_0.hdf5: a cosmological snapshot (Parameters/ComovingIntegrationOn = 1)") &&
                      Contains("Time = 0.9 is the scale factor a, not a time") && Contains("--times"));
    CHECK(std::count(e.begin(), e.end(), '\n') == 1);
    CHECK_FALSE(fs::exists(out));
  }
  // With the cosmic times given, the series is the rotation's.
  REQUIRE(twmock("intrinsic" + joined(files) + " --types 1 --times 1.50,1.52,1.54 --out " +
                     (dir / "given").string(),
                 dir, o, e) == 0);
  CHECK_THAT(*json_number(twmock_test::slurp(dir / "given" / "intrinsic.json"), "omega_p_series"),
             WithinRel(36.3, 1e-5));
  // One snapshot: its time is only reported, as unknown (null), never as a Gyr.
  REQUIRE(twmock("intrinsic " + files[2].string() + " --types 1 --out " + (dir / "one").string(), dir, o,
                 e) == 0);
  const std::string json = twmock_test::slurp(dir / "one" / "intrinsic.json");
  CHECK_THAT(json, Contains("\"time_gyr\": null"));
  CHECK_THAT(json, Contains("scale factor a = 0.9 "));
  CHECK_THAT(o, Contains("t = unknown"));
  const auto rows = twmock_test::read_csv(dir / "one" / "snapshots.csv");
  REQUIRE(rows.size() == 1);
  CHECK(rows[0].at("time_gyr").empty());
}

TEST_CASE("twmock intrinsic --external-potential: bad potentials are one line, exit 1, nothing written",
          "[cli][intrinsic][gravity][input]") {
  twmock_test::ScratchDir dir("intrinsic-potential");
  const auto files = rigid_series(dir, "pot", 36.3, {1.5}, 1.0, "Gyr");
  std::string o, e;
  const fs::path out = dir / "never";
  for (const std::string& bad :
       {std::string("burkert:mass_msun=1e11"), std::string("nfw:mass_msun=1e12,rs_kpc=-3"),
        std::string("hernquist:mass_msun=1e11"), std::string("table:") + (dir / "none.txt").string()}) {
    CAPTURE(bad);
    CHECK(twmock("intrinsic" + joined(files) + " --external-potential " + bad + " --out " + out.string(), dir,
                 o, e) == 1);
    CHECK_THAT(e, Contains("--external-potential"));
    CHECK(std::count(e.begin(), e.end(), '\n') == 1);
    CHECK_FALSE(fs::exists(out));
  }
  // A good one: corotation from gravity, said in intrinsic.json.
  REQUIRE(twmock("intrinsic" + joined(files) +
                     " --external-potential logarithmic:v0_kms=100,rc_kpc=5 --out " + (dir / "ok").string(),
                 dir, o, e) == 0);
  const std::string json = twmock_test::slurp(dir / "ok" / "intrinsic.json");
  CHECK_THAT(json, Contains("\"corotation_curve\": \"gravity\"") &&
                       Contains("\"external_potential\": \"logarithmic:v0_kms=100,rc_kpc=5\""));
  // A campaign's intrinsic truth takes the same potential from its config
  // (intrinsic.external_potential), and gives the same corotation.
  std::ofstream(dir / "run.yaml") << "snapshot: {path: " << files.front().string()
                                  << ", omega_true: intrinsic}\n"
                                     "intrinsic: {external_potential: 'logarithmic:v0_kms=100,rc_kpc=5'}\n"
                                     "view: {phi_bar: 45, incl: 60}\ntw: {methods: [tw_average]}\n";
  REQUIRE(twmock("run " + (dir / "run.yaml").string() + " --out " + (dir / "run").string() +
                     " --quiet --fft-estimate",
                 dir, o, e) == 0);
  std::string campaign_json;
  for (const auto& d : fs::directory_iterator(dir / "run" / "intrinsic"))
    if (fs::exists(d.path() / "intrinsic.json")) campaign_json = twmock_test::slurp(d.path() / "intrinsic.json");
  INFO(campaign_json);
  CHECK_THAT(campaign_json, Contains("\"corotation_curve\": \"gravity\""));
  REQUIRE(json_number(json, "corotation_kpc"));
  REQUIRE(json_number(campaign_json, "corotation_kpc"));
  // The campaign holds the particles in its own (Morton) order: the sums
  // agree to rounding, not bit for bit.
  CHECK_THAT(*json_number(campaign_json, "corotation_kpc"), WithinRel(*json_number(json, "corotation_kpc"), 1e-7));
}
