// `twmock measure FILE --incl I --pa PA --distance D` on survey products laid
// out from their published data models (tests/twcore/test_fits_survey_files.hpp
// cites them), filled with the built-in continuity-exact galaxy
// (mock::GalaxyModel::analytic_maps, docs/MODEL.md) whose pattern speed is
// Omega_b = 36.3 km/s/kpc by construction. Each failure of issue 9 has a case.
//
// Tolerance: 1% of Omega_b, the acceptance bound. With v_R = 0 the model's
// TW integrand is odd in X on every slit (docs/MODEL.md, "radial
// streaming"), so any slit cut symmetrically about the minor axis, by the
// field, the IFU footprint or a masked star, gives Omega_b up to the
// footprint's discretisation (~1e-4 on these maps, docs/TW_METHOD.md): a
// mask's expected effect on Omega_p is nil here, and masked files get the
// same bound. The failures the issue lists are all >= 10% (a PA sign flips
// Omega_p; an unmasked star, a 6-spaxel centre error, an unsubtracted +25
// km/s give 8.0, 10.2, 35.5 +- 28.9).
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <string>

#include "../twcore/test_fits_survey_files.hpp"
#include "mock/galaxy_model.hpp"
#include "test_measure_support.hpp"
#include "test_support.hpp"
#include "twcore/survey_maps.hpp"

namespace {

using twmock_test::read_csv;
using twmock_test::twmock;
constexpr double omega_b = 36.3;

// How the galaxy lies on the sky and on the file's grid.
struct Sky {
  int nx = 45, ny = 45;
  double spaxel_arcsec = 0.5;
  double north_deg = 90.0;  // grid angle of North from +X_grid
  bool east_ccw = true;     // North up, East left (the sky as seen)
  int nucleus[2] = {22, 22};
  double pa_sky_deg = 30.0;  // receding half, North through East
  double incl_deg = 50.0;
  double phi_bar_deg = 45.0;
  double distance_mpc = 80.0;
  double vsys_kms = 0.0;
  double coverage_radius = 21.0;  // spaxels around the grid centre with data (the IFU)
};

// The model on the file grid. analytic_maps uses twmock's grid, (East,
// North)-handed (twcore/sky_wcs.hpp), centred on its middle pixel: a file
// grid of the other handedness is its mirror image in x. On the file grid
// the receding half lies at grid angle north + PA (East counterclockwise of
// North) or north - PA; mirrored in x that angle a becomes 180 - a; PA_disk
// = 90 - a (conventions.hpp).
twmock_test::SurveyField model_field(const Sky& s) {
  const mock::GalaxyModel model(mock::GalaxyModelParams{});
  const int n = 2 * std::max(s.nx, s.ny) + 1, c0 = (n - 1) / 2;
  const double a_file = s.north_deg + (s.east_ccw ? s.pa_sky_deg : -s.pa_sky_deg);
  const double a_model = s.east_ccw ? 180.0 - a_file : a_file;
  mock::ViewParams view;
  view.phi_bar_deg = s.phi_bar_deg;
  view.incl_deg = s.incl_deg;
  view.pa_disk_deg = 90.0 - a_model;
  mock::AnalyticGrid grid;
  grid.nx = grid.ny = n;
  grid.spaxel_arcsec = s.spaxel_arcsec;
  grid.distance_mpc = s.distance_mpc;
  grid.supersample = 1;
  const twcore::MapSet m = model.analytic_maps(view, grid);
  twmock_test::SurveyField f;
  f.nx = s.nx;
  f.ny = s.ny;
  for (int iy = 0; iy < s.ny; ++iy) {
    for (int ix = 0; ix < s.nx; ++ix) {
      const int dx = ix - s.nucleus[0], dy = iy - s.nucleus[1];
      const int gx = c0 + (s.east_ccw ? -dx : dx), gy = c0 + dy;
      f.flux.push_back(m.flux(gx, gy) * 1.0e-7);  // any flux unit: TW is scale-free
      f.vel.push_back(m.velocity(gx, gy) + s.vsys_kms);
      f.sigma.push_back((*m.dispersion)(gx, gy));
      const double r = std::hypot(ix - 0.5 * (s.nx - 1), iy - 0.5 * (s.ny - 1));
      f.covered.push_back(r <= s.coverage_radius && m.flux(gx, gy) > 0.0 ? 1 : 0);
    }
  }
  return f;
}

// A DAP MAPS file of the sky: the WCS reference pixel at the grid centre
// (the bundle centre), OBJRA/OBJDEC at the nucleus.
twmock_test::DapFile dap_file(const Sky& s) {
  twmock_test::DapFile d;
  d.maps = model_field(s);
  d.wcs =
      twmock_test::field_wcs(s.spaxel_arcsec, s.north_deg, s.east_ccw, 0.5 * (s.nx + 1), 0.5 * (s.ny + 1));
  const auto obj = twmock_test::tan_pixel_to_sky(d.wcs, s.nucleus[0], s.nucleus[1]);
  d.objra = obj[0];
  d.objdec = obj[1];
  d.skycoo_nucleus[0] = s.nucleus[0];
  d.skycoo_nucleus[1] = s.nucleus[1];
  d.scinpvel = 6000.0;
  return d;
}

struct Measured {
  int code = 0;
  std::string out, err;
  std::map<std::string, std::string> tw_average, tw_fit;
};

Measured measure(const std::string& target, const std::string& flags, const twmock_test::ScratchDir& dir) {
  std::filesystem::remove_all(dir / "out");
  const auto r = twmock("measure " + target + " " + flags + " --out " + (dir / "out").string(), dir);
  Measured m{r.code, r.out, r.err, {}, {}};
  if (r.code != 0) return m;
  for (const auto& row : read_csv(dir / "out" / "results.csv")) {
    if (row.at("method") == "tw_average") m.tw_average = row;
    if (row.at("method") == "tw_fit") m.tw_fit = row;
  }
  return m;
}

double number(const std::map<std::string, std::string>& row, const std::string& col) {
  const auto it = row.find(col);
  REQUIRE(it != row.end());
  REQUIRE_FALSE(it->second.empty());
  return std::strtod(it->second.c_str(), nullptr);
}

void check_recovered(const Measured& m) {
  INFO(m.out << m.err);
  REQUIRE(m.code == 0);
  CHECK(m.tw_average.at("status") != "undefined");
  CHECK_THAT(number(m.tw_average, "omega_p"), Catch::Matchers::WithinRel(omega_b, 0.01));
  CHECK_THAT(number(m.tw_fit, "omega_p"), Catch::Matchers::WithinRel(omega_b, 0.01));
}

const std::string one_liner = "--incl 50 --distance 80";

}  // namespace

TEST_CASE(
    "MaNGA DAP MAPS: the one-liner recovers Omega_p on a clean file, PA 30, nucleus 6 spaxels off CRPIX",
    "[measure][survey][dap]") {
  twmock_test::ScratchDir dir("measure-dap-clean");
  Sky s;
  s.nucleus[0] = 22 + 6;  // the 6 spaxels off the reference pixel
  s.nucleus[1] = 22 - 2;
  write_manga_dap(dir / "manga-8138-12704-MAPS-HYB10-MILESHC-MASTARHC2.fits", dap_file(s));
  const auto m = measure((dir / "manga-8138-12704-MAPS-HYB10-MILESHC-MASTARHC2.fits").string(),
                         one_liner + " --pa 30", dir);
  check_recovered(m);
  // The geometry used is on every row: the nucleus from OBJRA/OBJDEC, the
  // sky PA converted to PA_disk = -30 on this North-up East-left grid.
  CHECK_THAT(number(m.tw_average, "centre_x_pix"), Catch::Matchers::WithinAbs(28.0, 1e-6));
  CHECK_THAT(number(m.tw_average, "centre_y_pix"), Catch::Matchers::WithinAbs(20.0, 1e-6));
  CHECK_THAT(number(m.tw_average, "pa_disk_deg"), Catch::Matchers::WithinAbs(-30.0, 1e-3));
  CHECK_THAT(number(m.tw_average, "pa_sky_deg"), Catch::Matchers::WithinAbs(30.0, 1e-3));
  CHECK(m.tw_average.at("layout") == "manga-dap");
  // The default slit on 0.5" spaxels is 2 whole spaxels (1.0"), not an error.
  CHECK(m.out.find("width 1\" (2 spaxels)") != std::string::npos);

  SECTION("the old docs' 180 - PA names the approaching half: Omega_p comes out negative") {
    const auto wrong = measure((dir / "manga-8138-12704-MAPS-HYB10-MILESHC-MASTARHC2.fits").string(),
                               one_liner + " --pa-grid 150", dir);
    REQUIRE(wrong.code == 0);
    CHECK_THAT(number(wrong.tw_average, "omega_p"), Catch::Matchers::WithinRel(-omega_b, 0.01));
    // --pa-grid -30 is --pa 30 on this grid.
    const auto same = measure((dir / "manga-8138-12704-MAPS-HYB10-MILESHC-MASTARHC2.fits").string(),
                              one_liner + " --pa-grid -30", dir);
    check_recovered(same);
  }
}

TEST_CASE("MaNGA DAP MAPS: PA 150 on a field rotated by 25 deg, velocities offset by +25 and +3000 km/s",
          "[measure][survey][dap]") {
  twmock_test::ScratchDir dir("measure-dap-rotated");
  Sky s;
  s.pa_sky_deg = 150.0;
  s.north_deg = 90.0 + 25.0;
  for (const double vsys : {25.0, 3000.0}) {
    s.vsys_kms = vsys;
    const auto path = dir / "maps.fits";
    write_manga_dap(path, dap_file(s));
    const auto m = measure(path.string(), one_liner + " --pa 150", dir);
    INFO("Vsys offset " << vsys);
    check_recovered(m);
    // The systemic velocity in the file's frame: what the reader subtracted
    // plus the TW fit's Vsys. 0.5 km/s: the fit's degeneracy resolution
    // bound (docs/TW_METHOD.md).
    CHECK_THAT(number(m.tw_average, "vsys_file_kms"), Catch::Matchers::WithinAbs(vsys, 0.5));
    CHECK(m.out.find(vsys > 500.0 ? "absolute velocities detected" : "velocity zero point offset") !=
          std::string::npos);
  }
  SECTION("--vsys gives it") {
    s.vsys_kms = 3000.0;
    write_manga_dap(dir / "maps.fits", dap_file(s));
    const auto m = measure((dir / "maps.fits").string(), one_liner + " --pa 150 --vsys 3000", dir);
    check_recovered(m);
    CHECK_THAT(number(m.tw_average, "vsys_subtracted_kms"), Catch::Matchers::WithinAbs(3000.0, 1e-9));
  }
}

TEST_CASE("MaNGA DAP MAPS: a foreground star masked in STELLAR_VEL_MASK is not data",
          "[measure][survey][dap]") {
  twmock_test::ScratchDir dir("measure-dap-star");
  Sky s;
  twmock_test::DapFile d = dap_file(s);
  // A bright star 3" from the nucleus, near the major axis: the DAP's fit
  // there is garbage (V = +400 km/s, 50x the flux), flagged FORESTAR (3) and
  // DONOTUSE (30). One more spaxel flagged UNRELIABLE (5) only keeps good
  // data: DONOTUSE alone masks.
  d.bits.assign(d.maps.size(), 0u);
  const int sx = s.nucleus[0] + 5, sy = s.nucleus[1] + 3;
  int n_star = 0;
  for (int iy = 0; iy < s.ny; ++iy) {
    for (int ix = 0; ix < s.nx; ++ix) {
      if (std::hypot(ix - sx, iy - sy) > 1.6) continue;
      const std::size_t k = static_cast<std::size_t>(iy * s.nx + ix);
      d.maps.vel[k] = 400.0;
      d.maps.flux[k] *= 50.0;
      d.bits[k] = (1u << 3) | (1u << 30);
      ++n_star;
    }
  }
  d.bits[static_cast<std::size_t>((s.nucleus[1] - 4) * s.nx + s.nucleus[0] - 7)] = 1u << 5;
  write_manga_dap(dir / "maps.fits", d);
  // Outside the bundle every spaxel is NOCOV | DONOTUSE as well.
  const int n_nocov = static_cast<int>(std::count(d.maps.covered.begin(), d.maps.covered.end(), 0));
  n_star += n_nocov;
  const auto m = measure((dir / "maps.fits").string(), one_liner + " --pa 30", dir);
  check_recovered(m);
  CHECK(m.out.find(std::to_string(n_star) + " spaxels masked by STELLAR_VEL_MASK") != std::string::npos);
  // The slits through the star are cut at it, symmetrically (slits.csv says so).
  const auto slits = read_csv(dir / "out" / "slits.csv");
  int cut = 0;
  for (const auto& row : slits) cut += row.at("length_limit") == "masked spaxel" ? 1 : 0;
  CHECK(cut > 0);

  SECTION("the same star without its mask bits is a wrong answer (the test can fail)") {
    d.bits.assign(d.maps.size(), 0u);
    write_manga_dap(dir / "maps.fits", d);
    const auto bad = measure((dir / "maps.fits").string(), one_liner + " --pa 30", dir);
    REQUIRE(bad.code == 0);
    CHECK(std::fabs(number(bad.tw_average, "omega_p") / omega_b - 1.0) > 0.05);
  }
  SECTION("--mask-bits adds bits to DONOTUSE") {
    const auto more = measure((dir / "maps.fits").string(), one_liner + " --pa 30 --mask-bits 5", dir);
    check_recovered(more);
    CHECK(more.out.find(std::to_string(n_star + 1) + " spaxels masked by STELLAR_VEL_MASK") !=
          std::string::npos);
  }
}

TEST_CASE("MaNGA DAP MAPS: gas kinematics by line name, distance from SCINPVEL", "[measure][survey][dap]") {
  twmock_test::ScratchDir dir("measure-dap-line");
  Sky s;
  write_manga_dap(dir / "maps.fits", dap_file(s));
  check_recovered(measure((dir / "maps.fits").string(), one_liner + " --pa 30 --line Ha-6564", dir));
  const auto wrong = measure((dir / "maps.fits").string(), one_liner + " --pa 30 --line Halpha", dir);
  CHECK(wrong.code == 1);
  CHECK(wrong.err.find("--line Halpha") != std::string::npos);
  CHECK(wrong.err.find("Ha-6564") != std::string::npos);  // the names it has

  // No --distance: the angular-diameter distance of z = SCINPVEL / c in the
  // stated cosmology, said on screen and used on every row.
  const auto z = measure((dir / "maps.fits").string(), "--incl 50 --pa 30", dir);
  REQUIRE(z.code == 0);
  CHECK_THAT(number(z.tw_average, "distance_mpc"),
             Catch::Matchers::WithinRel(twcore::angular_diameter_distance_mpc(6000.0 / 299792.458), 1e-12));
  CHECK(z.out.find("Planck 2018") != std::string::npos);
}

TEST_CASE("MaNGA DAP MAPS read with named extensions: an _IVAR error extension is never read as sigma",
          "[measure][survey][dap][input]") {
  twmock_test::ScratchDir dir("measure-dap-user");
  Sky s;
  write_manga_dap(dir / "maps.fits", dap_file(s));
  // The failure: SPX_MFLUX_IVAR given as the error extension was
  // taken as 1-sigma errors and every slit came out undefined.
  const auto m =
      measure((dir / "maps.fits").string(),
              one_liner +
                  " --pa 30 --centre-pix 22,22 --flux-ext SPX_MFLUX --flux-err-ext SPX_MFLUX_IVAR "
                  "--vel-ext STELLAR_VEL --vel-err-ext STELLAR_VEL_IVAR --mask-ext STELLAR_VEL_MASK "
                  "--sigma-ext '' --binid-ext '' --cube-ext ''",
              dir);
  check_recovered(m);
  CHECK(m.out.find("SPX_MFLUX_IVAR: inverse variances") != std::string::npos);
}

TEST_CASE("wrong layouts and contradictory inputs: one clear line, exit 1, no results",
          "[measure][survey][input]") {
  twmock_test::ScratchDir dir("measure-survey-bad");
  Sky s;
  twmock_test::DapFile d = dap_file(s);
  write_manga_dap(dir / "maps.fits", d);
  const std::string maps = (dir / "maps.fits").string();
  auto fails = [&](const std::string& flags, std::initializer_list<const char*> words) {
    const auto m = measure(maps, flags, dir);
    INFO(flags << "\n" << m.out << m.err);
    CHECK(m.code == 1);
    CHECK(std::count(m.err.begin(), m.err.end(), '\n') == 1);
    for (const char* w : words) CHECK(m.err.find(w) != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(dir / "out" / "results.csv"));
  };
  fails(one_liner + " --pa 30 --layout phangs", {"V_STARS"});
  fails(one_liner + " --pa 30 --layout gist", {"GIST"});
  fails(one_liner + " --pa 30 --centre 150,30 --centre-pix 3,4", {"--centre", "--centre-pix"});
  fails(one_liner + " --pa 30 --pa-grid 10", {"--pa", "--pa-grid"});
  fails(one_liner + " --pa 30 --layout manga-dap --flux-ext FLUX", {"--flux-ext", "--layout"});
  fails(one_liner, {"--pa"});
  fails("--pa 30 --distance 80", {"--incl"});
  fails(one_liner + " --pa 30 --slit-width -1", {"--slit-width -1"});
  fails(one_liner + " --pa 30 --half-length -2", {"--half-length -2"});
  fails("--incl 50 --pa 30 --distance -3", {"--distance -3"});
  fails(one_liner + " --pa 30 --centre 10,-40", {"--centre", "maps.fits"});
  fails(one_liner + " --pa 30 --centre 150.01,30", {"--centre", "outside"});
  // OBJRA/OBJDEC and SPX_SKYCOO disagreeing by 3 spaxels: the file contradicts itself.
  d.skycoo_nucleus[0] += 3.0;
  write_manga_dap(dir / "maps.fits", d);
  fails(one_liner + " --pa 30", {"OBJRA/OBJDEC", "SPX_SKYCOO", "contradicts"});
}

TEST_CASE("nGIST run: bin tables through BIN_ID, or the maps; integer centre and 6-spaxel slits",
          "[measure][survey][gist]") {
  twmock_test::ScratchDir dir("measure-gist");
  // MUSE: 0.2" spaxels, North up East left, the centre the user set as ORIGIN.
  Sky s;
  s.nx = s.ny = 81;
  s.spaxel_arcsec = 0.2;
  s.nucleus[0] = 44;
  s.nucleus[1] = 38;
  s.distance_mpc = 100.0;
  s.pa_sky_deg = 90.0;  // major axis East-West: PA_disk = -90, rows along X_grid
  s.coverage_radius = 38.0;
  s.vsys_kms = 12.0;  // nGIST velocities are relative to the configured redshift; this one is a bit off
  twmock_test::GistRun run;
  run.maps = model_field(s);
  run.wcs = twmock_test::field_wcs(0.2, 90.0, true, 41.0, 41.0, 49.9, -20.1);
  run.pixsize = 0.2;
  run.origin[0] = s.nucleus[0];
  run.origin[1] = s.nucleus[1];
  // A spaxel outside the bins whose BIN_ID reads 0 (GIST's -0): only the mask file tells.
  run.zero_bin_masked = 0;
  const auto rundir = dir / "NGC0000";
  std::filesystem::create_directories(rundir);
  write_gist_tables(rundir, "NGC0000", run);
  const std::string flags = "--incl 50 --distance 100 --pa 90";

  // The failure: "no image extension 'KIN_DATA' ... the file has: KIN_DATA".
  for (const auto& target : {rundir, rundir / "NGC0000_kin.fits", rundir / "NGC0000_table.fits"}) {
    const auto m = measure(target.string(), flags, dir);
    INFO(target);
    check_recovered(m);
    CHECK(m.tw_average.at("layout") == "gist");
    // Default slits: 6 whole spaxels (1.2"), which cannot tile rows about an
    // integer centre: auto takes the exact footprint instead of an error.
    CHECK(m.out.find("width 1.2\" (6 spaxels)") != std::string::npos);
    CHECK(m.out.find("footprint exact (auto: whole rows do not tile these slits)") != std::string::npos);
  }
  const auto aligned = measure(rundir.string(), flags + " --footprint aligned", dir);
  CHECK(aligned.code == 1);
  CHECK(aligned.err.find("--footprint") != std::string::npos);

  // The maps: NaN outside, the centre from the table beside them.
  write_gist_maps(rundir, "NGC0000", run);
  check_recovered(measure((rundir / "NGC0000_KIN_maps.fits").string(), flags, dir));
  std::filesystem::remove(rundir / "NGC0000_table.fits");
  const auto no_centre = measure((rundir / "NGC0000_KIN_maps.fits").string(), flags, dir);
  CHECK(no_centre.code == 1);
  CHECK(no_centre.err.find("--centre") != std::string::npos);
  check_recovered(measure((rundir / "NGC0000_KIN_maps.fits").string(), flags + " --centre-pix 44,38", dir));
}

TEST_CASE("PHANGS-MUSE MAPS: absolute velocities, a rotated mosaic WCS, NaN outside, the centre on the sky",
          "[measure][survey][phangs]") {
  twmock_test::ScratchDir dir("measure-phangs");
  Sky s;
  s.nx = s.ny = 81;
  s.spaxel_arcsec = 0.2;
  s.north_deg = 90.0 - 40.0;
  s.nucleus[0] = 37;
  s.nucleus[1] = 45;
  s.distance_mpc = 100.0;
  s.pa_sky_deg = 150.0;
  s.vsys_kms = 3000.0;
  s.coverage_radius = 38.0;
  const auto wcs = twmock_test::field_wcs(0.2, s.north_deg, true, 41.0, 41.0, 40.1, -0.5);
  write_phangs(dir / "NGC0000_MAPS.fits", model_field(s), wcs);
  const auto centre = twmock_test::tan_pixel_to_sky(wcs, s.nucleus[0], s.nucleus[1]);
  char c[96];
  std::snprintf(c, sizeof(c), " --centre %.12f,%.12f", centre[0], centre[1]);
  const std::string path = (dir / "NGC0000_MAPS.fits").string();
  const auto m = measure(path, "--incl 50 --distance 100 --pa 150" + std::string(c), dir);
  check_recovered(m);
  CHECK(m.tw_average.at("layout") == "phangs");
  CHECK_THAT(number(m.tw_average, "centre_x_pix"), Catch::Matchers::WithinAbs(37.0, 1e-6));
  CHECK_THAT(number(m.tw_average, "vsys_file_kms"), Catch::Matchers::WithinAbs(3000.0, 0.5));
  check_recovered(measure(path, "--incl 50 --distance 100 --pa 150 --line HA6562" + std::string(c), dir));
  // No object coordinates in PHANGS MAPS and no distance: the flags to give.
  const auto no_centre = measure(path, "--incl 50 --distance 100 --pa 150", dir);
  CHECK(no_centre.code == 1);
  CHECK(no_centre.err.find("--centre") != std::string::npos);
  const auto no_distance = measure(path, "--incl 50 --pa 150" + std::string(c), dir);
  CHECK(no_distance.code == 1);
  CHECK(no_distance.err.find("--distance") != std::string::npos);
  CHECK(no_distance.err.find("distance_mpc") == std::string::npos);
}

TEST_CASE("--config FILE takes the tw: section; flags override it; messages name what was typed",
          "[measure][survey][config]") {
  twmock_test::ScratchDir dir("measure-config");
  Sky s;
  write_manga_dap(dir / "maps.fits", dap_file(s));
  const std::string maps = (dir / "maps.fits").string();
  {
    std::ofstream y(dir / "tw.yaml");
    y << "tw:\n  methods: [tw_average, tw_fit]\n  slit_width_arcsec: 1.5\n  half_length_kpc: 8\n";
  }
  const auto m = measure(maps, one_liner + " --pa 30 --config " + (dir / "tw.yaml").string(), dir);
  check_recovered(m);
  CHECK(m.out.find("width 1.5\"") != std::string::npos);
  const auto over = measure(
      maps, one_liner + " --pa 30 --slit-width 2spx --pa-scan --config " + (dir / "tw.yaml").string(), dir);
  check_recovered(over);
  CHECK(over.out.find("width 1\" (2 spaxels)") != std::string::npos);
  CHECK(std::filesystem::exists(dir / "out" / "pa_scan.csv"));
  {
    std::ofstream y(dir / "bad.yaml");
    y << "tw:\n  convergence:\n    tolerance: 0\n";
  }
  const auto bad = measure(maps, one_liner + " --pa 30 --config " + (dir / "bad.yaml").string(), dir);
  CHECK(bad.code == 1);
  CHECK(bad.err.find("bad.yaml") != std::string::npos);
  CHECK(bad.err.find("tw.convergence.tolerance") != std::string::npos);
}

TEST_CASE("Monte Carlo over noise, PA, centre and inclination on a MaNGA-sized map",
          "[.][science][measure]") {
  // 74 x 74 spaxels (a 127-fibre bundle's MAPS). Run time is recorded in
  // docs/REAL_DATA.md, not asserted.
  twmock_test::ScratchDir dir("measure-dap-mc");
  Sky s;
  s.nx = s.ny = 74;
  s.nucleus[0] = s.nucleus[1] = 37;
  s.coverage_radius = 36.0;
  write_manga_dap(dir / "maps.fits", dap_file(s));
  const auto m =
      measure((dir / "maps.fits").string(),
              one_liner + " --pa 30 --monte-carlo 200 --sigma-pa 2 --sigma-centre 0.5 --sigma-incl 3", dir);
  check_recovered(m);
  const double err = number(m.tw_average, "omega_err_monte_carlo");
  CHECK(err > 0.0);
  CHECK(err < omega_b);
}
