// The survey-layout readers (twcore/survey_maps.hpp) on small files written
// from the published data models (test_fits_survey_files.hpp cites them),
// with values that show which extension, channel, bit and bin was read.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <iterator>
#include <string>

#include "test_fits_raw.hpp"
#include "test_fits_survey_files.hpp"
#include "test_support.hpp"
#include "twcore/error.hpp"
#include "twcore/fits_io.hpp"
#include "twcore/slits.hpp"
#include "twcore/survey_maps.hpp"

namespace {

using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

// A small field whose values name their spaxel: flux 1 + k/100, velocity
// 10 (ix - cx) - 7 (iy - cy) + vsys (point-symmetric about (cx, cy), the
// middle pixel unless given), all covered but the corners.
twmock_test::SurveyField small_field(int nx, int ny, double vsys = 0.0, int cx = -1, int cy = -1) {
  if (cx < 0) cx = (nx - 1) / 2;
  if (cy < 0) cy = (ny - 1) / 2;
  twmock_test::SurveyField f;
  f.nx = nx;
  f.ny = ny;
  for (int iy = 0; iy < ny; ++iy) {
    for (int ix = 0; ix < nx; ++ix) {
      const std::size_t k = static_cast<std::size_t>(iy * nx + ix);
      f.flux.push_back(1.0 + 0.01 * static_cast<double>(k));
      f.vel.push_back(10.0 * (ix - cx) - 7.0 * (iy - cy) + vsys);
      f.sigma.push_back(60.0);
      const bool corner = (ix == 0 || ix == nx - 1) && (iy == 0 || iy == ny - 1);
      f.covered.push_back(corner ? 0 : 1);
    }
  }
  return f;
}

twmock_test::DapFile small_dap(int nx = 11, int ny = 9) {
  twmock_test::DapFile d;
  d.maps = small_field(nx, ny);
  d.wcs = twmock_test::field_wcs(0.5, 90.0, true, 6.0, 5.0);  // reference pixel (5, 4), 0-based
  const auto obj = twmock_test::tan_pixel_to_sky(d.wcs, 5.0, 4.0);
  d.objra = obj[0];
  d.objdec = obj[1];
  d.skycoo_nucleus[0] = 5.0;
  d.skycoo_nucleus[1] = 4.0;
  return d;
}

twcore::SurveyReadOptions sky(double pa = 30.0) {
  twcore::SurveyReadOptions o;
  o.sky_pa_deg = pa;
  o.incl_deg = 50.0;
  o.distance_mpc = 80.0;
  return o;
}

}  // namespace

TEST_CASE("layouts are told by their content, not their names", "[fits][survey][input]") {
  twmock_test::ScratchDir dir("survey-detect");
  write_manga_dap(dir / "a.fits", small_dap());
  CHECK(twcore::detect_layout(dir / "a.fits") == twcore::MapLayout::manga_dap);
  write_phangs(dir / "b.fits", small_field(9, 9), twmock_test::field_wcs(0.2, 90.0, true, 5.0, 5.0));
  CHECK(twcore::detect_layout(dir / "b.fits") == twcore::MapLayout::phangs);
  twmock_test::GistRun run;
  run.maps = small_field(9, 7);
  run.wcs = twmock_test::field_wcs(0.2, 90.0, true, 5.0, 4.0);
  run.origin[0] = 4.0;
  run.origin[1] = 3.0;
  write_gist_tables(dir.path(), "RUN", run);
  write_gist_maps(dir.path(), "RUN", run);
  for (const char* f :
       {"RUN_table.fits", "RUN_kin.fits", "RUN_KIN_maps.fits", "RUN_SPATIAL_BINNING_maps.fits"})
    CHECK(twcore::detect_layout(dir / f) == twcore::MapLayout::gist);
  CHECK(twcore::detect_layout(dir.path()) == twcore::MapLayout::gist);
  {
    twmock_test::RawFits f(dir / "odd.fits");
    f.image("SOMETHING", 3, 3, 1, std::vector<double>(9, 1.0));
    f.close();
  }
  CHECK_THROWS_WITH(
      twcore::detect_layout(dir / "odd.fits"),
      Catch::Matchers::Contains("cannot tell the layout") && Catch::Matchers::Contains("SOMETHING"));
  CHECK_THROWS_AS(twcore::parse_layout("califa", "--layout"), twcore::ConfigError);
}

TEST_CASE("MaNGA DAP: DONOTUSE masks, other bits do not, named bits do; ivar becomes sigma",
          "[fits][survey][dap]") {
  twmock_test::ScratchDir dir("survey-dap");
  twmock_test::DapFile d = small_dap();
  d.bits.assign(d.maps.size(), 0u);
  d.bits[3 * 11 + 2] = 1u << 30;  // DONOTUSE
  d.bits[3 * 11 + 7] = 1u << 5;   // UNRELIABLE only: data
  d.bits[6 * 11 + 8] = (1u << 5) | (1u << 8);
  write_manga_dap(dir / "m.fits", d);
  const auto s = twcore::read_survey_maps(dir / "m.fits", sky());
  const twcore::MapSet& m = s.maps;
  CHECK(s.layout == twcore::MapLayout::manga_dap);
  CHECK_FALSE(m.valid(2, 3));
  CHECK(m.valid(7, 3));
  CHECK(m.valid(8, 6));
  CHECK_FALSE(m.valid(0, 0));  // NOCOV | DONOTUSE outside the bundle
  CHECK(s.n_masked == 4 + 1);
  // SPX_MFLUX is written as float32: compare at its precision (6e-8).
  CHECK_THAT(m.flux(4, 4), WithinRel(1.0 + 0.01 * (4 * 11 + 4), 1e-6));
  CHECK(m.velocity_err);
  CHECK_THAT((*m.velocity_err)(4, 4), WithinRel(5.0, 1e-6));  // ivar 1/25 -> 5 km/s
  CHECK_THAT((*m.flux_err)(4, 4), WithinRel(0.01 * m.flux(4, 4), 1e-5));
  REQUIRE(m.bin_id);
  CHECK((*m.bin_id)[4 * 11 + 4] == 4 * 11 + 4);
  // Centre from OBJRA/OBJDEC through the WCS, consistent with SPX_SKYCOO.
  CHECK_THAT(m.geometry.centre_x_pix, WithinAbs(5.0, 1e-6));
  CHECK_THAT(m.geometry.centre_y_pix, WithinAbs(4.0, 1e-6));
  CHECK(s.centre_source.find("OBJRA/OBJDEC") != std::string::npos);
  CHECK_THAT(m.geometry.spaxel_arcsec, WithinRel(0.5, 1e-9));
  CHECK_THAT(m.geometry.pa_disk_deg, WithinAbs(-30.0, 1e-6));
  REQUIRE(s.sky_pa_deg);
  CHECK_THAT(*s.sky_pa_deg, WithinAbs(30.0, 1e-6));

  auto o = sky();
  o.mask_bits = {5};
  const auto s5 = twcore::read_survey_maps(dir / "m.fits", o);
  CHECK_FALSE(s5.maps.valid(7, 3));
  CHECK_FALSE(s5.maps.valid(8, 6));
  o.mask_bits = {64};
  CHECK_THROWS_AS(twcore::read_survey_maps(dir / "m.fits", o), twcore::ConfigError);
}

TEST_CASE("MaNGA DAP: emission lines by their C<n> name, with the emission-line binning",
          "[fits][survey][dap]") {
  twmock_test::ScratchDir dir("survey-dap-line");
  write_manga_dap(dir / "m.fits", small_dap());
  auto o = sky();
  o.line = "Ha-6564";
  const auto s = twcore::read_survey_maps(dir / "m.fits", o);
  // The H-alpha channel holds the field; every other channel 900 + c.
  CHECK_THAT(s.maps.velocity(6, 4), WithinAbs(10.0, 1e-4));
  o.line = "ha-6564";  // names compare without case
  CHECK_NOTHROW(twcore::read_survey_maps(dir / "m.fits", o));
  o.line = "Halpha";
  CHECK_THROWS_WITH(twcore::read_survey_maps(dir / "m.fits", o),
                    Catch::Matchers::Contains("Halpha") && Catch::Matchers::Contains("NII-6585"));
}

TEST_CASE("MaNGA DAP: a redshift distance, and OBJRA/OBJDEC contradicting SPX_SKYCOO",
          "[fits][survey][dap][input]") {
  twmock_test::ScratchDir dir("survey-dap-geo");
  twmock_test::DapFile d = small_dap();
  write_manga_dap(dir / "m.fits", d);
  auto o = sky();
  o.distance_mpc.reset();
  const auto s = twcore::read_survey_maps(dir / "m.fits", o);
  REQUIRE(s.redshift);
  CHECK_THAT(*s.redshift, WithinRel(6000.0 / 299792.458, 1e-12));
  CHECK_THAT(s.maps.geometry.distance_mpc, WithinRel(86.48144708785749, 1e-6));
  d.skycoo_nucleus[1] += 2.0;
  write_manga_dap(dir / "m.fits", d);
  CHECK_THROWS_WITH(twcore::read_survey_maps(dir / "m.fits", sky()),
                    Catch::Matchers::Contains("contradicts"));
  auto pix = sky();
  pix.centre_pix = twcore::PixelPoint{5.0, 6.0};  // the user's centre settles it
  CHECK(twcore::read_survey_maps(dir / "m.fits", pix).maps.geometry.centre_y_pix == 6.0);
}

TEST_CASE("angular-diameter distances match astropy's FlatLambdaCDM(67.7, 0.31)",
          "[fits][survey][cosmology]") {
  // astropy 5.2.1: FlatLambdaCDM(H0=67.7, Om0=0.31, Tcmb0=0).angular_diameter_distance(z).
  // Simpson's rule with 2000 steps is exact to ~1e-12; the bound is round-off of the quadrature.
  CHECK_THAT(twcore::angular_diameter_distance_mpc(0.02), WithinRel(86.42307343283476, 1e-9));
  CHECK_THAT(twcore::angular_diameter_distance_mpc(0.1), WithinRel(393.04385317336374, 1e-9));
  CHECK_THAT(twcore::angular_diameter_distance_mpc(1.0), WithinRel(1698.018198347364, 1e-9));
  CHECK_THROWS_AS(twcore::angular_diameter_distance_mpc(-0.01), twcore::InputError);
}

TEST_CASE("GIST tables: kinematics of each bin reach its spaxels through BIN_ID", "[fits][survey][gist]") {
  twmock_test::ScratchDir dir("survey-gist");
  twmock_test::GistRun run;
  run.maps = small_field(9, 7, 4.0, 3, 2);
  run.wcs = twmock_test::field_wcs(0.2, 90.0, true, 5.0, 4.0);
  run.pixsize = 0.2;
  run.origin[0] = 3.0;
  run.origin[1] = 2.0;
  run.zero_bin_masked = 0;  // corner (0, 0): BIN_ID -0, only the mask file says it is outside
  write_gist_tables(dir.path(), "G", run);
  const auto s = twcore::read_survey_maps(dir / "G_kin.fits", sky());
  const twcore::MapSet& m = s.maps;
  REQUIRE(m.nx() == 9);
  REQUIRE(m.ny() == 7);
  for (int iy = 0; iy < 7; ++iy) {
    for (int ix = 0; ix < 9; ++ix) {
      const std::size_t k = static_cast<std::size_t>(iy * 9 + ix);
      if (run.maps.covered[k] == 0) {
        CHECK_FALSE(m.valid(ix, iy));
        continue;
      }
      CHECK(m.valid(ix, iy));
      // The relative velocity kept (the estimate, 4 km/s, is within the fit's range).
      CHECK(m.velocity(ix, iy) == run.maps.vel[k]);
      CHECK(m.flux(ix, iy) == run.maps.flux[k]);
    }
  }
  // X = (ix - 3) 0.2 is not exact in binary: the origin comes back to round-off.
  CHECK_THAT(m.geometry.centre_x_pix, WithinAbs(3.0, 1e-12));
  CHECK_THAT(m.geometry.centre_y_pix, WithinAbs(2.0, 1e-12));
  CHECK(m.geometry.spaxel_arcsec == 0.2);
  CHECK(s.vsys_kms == 0.0);
  REQUIRE(s.vsys_estimate_kms);
  CHECK_THAT(*s.vsys_estimate_kms, WithinAbs(4.0, 1e-9));
  CHECK((*m.velocity_err)(4, 4) == 3.0);
  // The WCS of the three-axis cube gives the celestial part. North at the
  // centre, one pixel off the reference, is turned by the meridians'
  // convergence, d(RA) sin(Dec) = 0.2" / cos 30 x sin 30 = 3.2e-5 deg.
  REQUIRE(s.wcs);
  CHECK_THAT(m.geometry.pa_disk_deg, WithinAbs(-30.0 + 3.2e-5, 2e-6));
}

TEST_CASE("GIST tables: damaged or inconsistent tables are errors, not maps", "[fits][survey][gist][input]") {
  twmock_test::ScratchDir dir("survey-gist-bad");
  twmock_test::GistRun run;
  run.maps = small_field(9, 7);
  run.wcs = twmock_test::field_wcs(0.2, 90.0, true, 5.0, 4.0);
  run.origin[0] = 3.0;
  run.origin[1] = 2.0;
  write_gist_tables(dir.path(), "G", run);
  SECTION("a table claiming more rows than the file holds") {
    std::string bytes = twmock_test::slurp(dir / "G_table.fits");
    const auto tab = bytes.find("XTENSION= 'BINTABLE'");
    const auto card = bytes.find("NAXIS2  =", tab);
    REQUIRE(card != std::string::npos);
    bytes.replace(card + 10, 20, "          2000000000");
    std::ofstream(dir / "G_table.fits", std::ios::binary) << bytes;
    CHECK_THROWS_WITH(twcore::read_survey_maps(dir / "G_kin.fits", sky()),
                      Catch::Matchers::Contains("more than the file holds"));
  }
  SECTION("BIN_ID beyond the kinematics table") {
    twmock_test::RawFits f(dir / "G_kin.fits");
    f.table("KIN_DATA", {"V", "SIGMA", "FORM_ERR_V"}, {"D", "D", "D"},
            {{1.0, 2.0}, {50.0, 50.0}, {3.0, 3.0}});
    f.close();
    CHECK_THROWS_WITH(twcore::read_survey_maps(dir / "G_kin.fits", sky()),
                      Catch::Matchers::Contains("BIN_ID") && Catch::Matchers::Contains("G_kin.fits"));
  }
  SECTION("no PIXSIZE") {
    twmock_test::RawFits f(dir / "G_table.fits");
    f.table("TABLE", {"BIN_ID", "X", "Y", "FLUX"}, {"J", "D", "D", "D"}, {{0.0}, {0.0}, {0.0}, {1.0}});
    f.close();
    CHECK_THROWS_WITH(twcore::read_survey_maps(dir / "G_kin.fits", sky()),
                      Catch::Matchers::Contains("PIXSIZE"));
  }
}

TEST_CASE("GIST maps and PHANGS MAPS: NaN is masked, never data", "[fits][survey][gist][phangs]") {
  twmock_test::ScratchDir dir("survey-nan");
  twmock_test::GistRun run;
  run.maps = small_field(9, 7);
  run.wcs = twmock_test::field_wcs(0.2, 90.0, true, 5.0, 4.0);
  run.origin[0] = 4.0;
  run.origin[1] = 3.0;
  write_gist_maps(dir.path(), "G", run);
  auto o = sky();
  o.centre_pix = twcore::PixelPoint{4.0, 3.0};
  const auto g = twcore::read_survey_maps(dir / "G_KIN_maps.fits", o);
  CHECK_FALSE(g.maps.valid(0, 0));
  CHECK(g.maps.velocity(0, 0) == 0.0);
  CHECK(g.maps.valid(4, 3));
  CHECK(g.n_masked == 4);

  write_phangs(dir / "P.fits", small_field(9, 9, 1500.0), twmock_test::field_wcs(0.2, 90.0, true, 5.0, 5.0));
  o.centre_pix = twcore::PixelPoint{4.0, 4.0};
  const auto p = twcore::read_survey_maps(dir / "P.fits", o);
  CHECK(p.n_masked == 4);
  // Absolute velocities: detected and subtracted (the field is exactly point-symmetric).
  CHECK_THAT(p.vsys_kms, WithinAbs(1500.0, 1e-3));
  CHECK_THAT(p.maps.velocity(5, 4), WithinAbs(10.0, 1e-3));
  CHECK(p.vsys_source.find("absolute velocities detected") != std::string::npos);
  o.vsys_kms = 1490.0;
  CHECK_THAT(twcore::read_survey_maps(dir / "P.fits", o).maps.velocity(5, 4), WithinAbs(20.0, 1e-3));
}

TEST_CASE("error extensions: the header says ivar; an option saying otherwise is an error",
          "[fits][survey][input]") {
  twmock_test::ScratchDir dir("survey-ivar");
  write_manga_dap(dir / "m.fits", small_dap());
  twcore::FitsReadOptions o;
  o.flux_ext = "SPX_MFLUX";
  o.flux_err_ext = "SPX_MFLUX_IVAR";
  o.velocity_ext = "STELLAR_VEL";
  o.velocity_err_ext = "STELLAR_VEL_IVAR";
  o.mask_ext = "";
  o.binid_ext = o.cube_ext = o.dispersion_ext = "";
  o.pa_disk_deg = 90.0;
  o.distance_mpc = 80.0;
  const twcore::MapSet m = twcore::read_maps(dir / "m.fits", o);
  CHECK_THAT((*m.velocity_err)(4, 4), WithinRel(5.0, 1e-6));
  o.errors_are_ivar = false;
  o.option_names = {{"errors_are_ivar", "--sigma-errors"}};
  CHECK_THROWS_WITH(twcore::read_maps(dir / "m.fits", o), Catch::Matchers::Contains("HDUCLAS3 = 'INVMSE'") &&
                                                              Catch::Matchers::Contains("--sigma-errors"));
}

TEST_CASE("twmock maps written with a sky centre read back through their celestial WCS",
          "[fits][survey][wcs]") {
  twmock_test::ScratchDir dir("survey-twmock-sky");
  twcore::MapSet m = twmock_test::make_full_mapset(21, 15);
  m.geometry.centre_x_pix = 10.0;
  m.geometry.centre_y_pix = 7.0;
  twcore::FitsWriteOptions w;
  w.centre_sky = twcore::SkyCoord{150.25, -20.5};
  twcore::write_maps(m, dir / "sky.fits", w);
  // The plain reader is unchanged (SPAXSIZE, CRPIX, FLUXUNIT).
  const twcore::MapSet back = twcore::read_maps(dir / "sky.fits");
  CHECK(back.flux_unit == m.flux_unit);
  CHECK(back.geometry.centre_x_pix == 10.0);
  CHECK(back.geometry.spaxel_arcsec == m.geometry.spaxel_arcsec);
  // A sky PA on twmock's (East, North) grid is PA_disk itself; the centre by RA/Dec.
  auto o = sky(30.0);
  o.centre_sky = twcore::sky_offset({150.25, -20.5}, 90.0, 0.8);  // 0.8" East = 2 pixels along +X
  const auto s = twcore::read_survey_maps(dir / "sky.fits", o);
  CHECK(s.layout == twcore::MapLayout::twmock);
  REQUIRE(s.wcs);
  // North at the centre, 0.8" East of the reference: turned by d(RA) sin(Dec)
  // = 0.8" / cos 20.5 x sin(-20.5) = -8.3e-5 deg (meridian convergence).
  CHECK_THAT(s.maps.geometry.pa_disk_deg, WithinAbs(30.0 + 8.3e-5, 2e-6));
  CHECK_THAT(s.maps.geometry.centre_x_pix, WithinAbs(12.0, 1e-6));
  CHECK_THAT(s.maps.geometry.centre_y_pix, WithinAbs(7.0, 1e-6));
  // Without a celestial WCS the same convention holds by definition.
  twcore::write_maps(m, dir / "plain.fits");
  CHECK_THAT(twcore::read_survey_maps(dir / "plain.fits", sky(30.0)).maps.geometry.pa_disk_deg,
             WithinAbs(30.0, 1e-12));
}

TEST_CASE("slit widths in arcsec, spaxels or kpc; the default near 1.2\" in whole spaxels",
          "[tw][slits][input]") {
  twcore::SkyGeometry g;
  g.spaxel_arcsec = 0.5;
  g.distance_mpc = 100.0;
  CHECK(twcore::parse_slit_width_arcsec("1.2", g, "--slit-width") == 1.2);
  CHECK(twcore::parse_slit_width_arcsec("3spx", g, "--slit-width") == 1.5);
  CHECK_THAT(twcore::parse_slit_width_arcsec("0.4848kpc", g, "--slit-width"), WithinRel(1.0, 1e-4));
  CHECK_THROWS_WITH(twcore::parse_slit_width_arcsec("2 parsec", g, "--slit-width"),
                    Catch::Matchers::Contains("--slit-width 2 parsec"));
  CHECK_THROWS_AS(twcore::parse_slit_width_arcsec("-1", g, "--slit-width"), twcore::ConfigError);
  CHECK(twcore::default_slit_width_arcsec(0.4) == 1.2);  // the paper's 3 x 0.4"
  CHECK(twcore::default_slit_width_arcsec(0.5) == 1.0);  // MaNGA: 2 spaxels (2.4 rounds to 2)
  CHECK_THAT(twcore::default_slit_width_arcsec(0.2), WithinRel(1.2, 1e-15));  // MUSE: 6 spaxels
  CHECK(twcore::default_slit_width_arcsec(2.0) == 2.0);                       // at least one spaxel
}

TEST_CASE("the systemic velocity from point-symmetric pairs, on and off the pixel grid", "[fits][survey][vsys]") {
  // V = 10 (x - cx) - 7 (y - cy) + 42 is odd about (cx, cy) up to 42, and
  // bilinear interpolation is exact on a linear field: the estimate is 42 to
  // round-off for an integer, a half-integer and an arbitrary centre.
  for (const auto& c : {std::pair{6.0, 5.0}, std::pair{6.5, 4.5}, std::pair{5.3, 4.8}}) {
    twcore::MapSet m;
    m.flux = twcore::Image(13, 11, 1.0);
    m.velocity = twcore::Image(13, 11);
    m.geometry.centre_x_pix = c.first;
    m.geometry.centre_y_pix = c.second;
    for (int iy = 0; iy < 11; ++iy)
      for (int ix = 0; ix < 13; ++ix) m.velocity(ix, iy) = 10.0 * (ix - c.first) - 7.0 * (iy - c.second) + 42.0;
    m.mask.assign(m.flux.size(), 1);
    m.mask[m.flux.index(2, 3)] = 0;  // a masked spaxel and its partner drop out
    m.velocity(2, 3) = 1.0e4;
    const auto v = twcore::estimate_systemic_velocity(m);
    REQUIRE(v);
    CHECK_THAT(*v, WithinAbs(42.0, 1e-9));
  }
  twcore::MapSet none;
  none.flux = twcore::Image(3, 3, 0.0);  // no positive flux: no pair
  none.velocity = twcore::Image(3, 3, 5.0);
  none.geometry.centre_x_pix = none.geometry.centre_y_pix = 1.0;
  CHECK_FALSE(twcore::estimate_systemic_velocity(none).has_value());
}
