// write_layout (twcore/survey_write.hpp): a map set written as MaNGA DAP MAPS
// and as an nGIST run is told apart by read_survey_maps from its content and
// read back as the same maps, mirrored in x (East left), at the survey's
// storage precision; what a layout cannot hold is one InputError, no file.
// (The files are checked against the data models with astropy by
// tests/pipelines/survey_py/test_mock_layouts.py.)
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>

#include "test_fits_raw.hpp"
#include "test_support.hpp"
#include "twcore/error.hpp"
#include "twcore/survey_maps.hpp"
#include "twcore/survey_write.hpp"

using Catch::Matchers::Contains;

namespace {

twcore::MapSet layout_maps() {
  twcore::MapSet m = twmock_test::make_full_mapset(21, 15);
  m.flux(1, 0) = 2.5;  // float32 holds every other value of the full set
  m.flux(2, 0) = 1.5;
  (*m.flux_err)(1, 0) = 0.25;
  (*m.flux_err)(2, 0) = 0.15;
  m.bin_id.reset();  // one bin per spaxel: the velocities vary within the full set's bins
  m.n_bins.reset();
  m.losvd.reset();
  return m;
}

twcore::SurveyReadOptions sky_options(const twcore::MapSet& m) {
  twcore::SurveyReadOptions o;
  o.incl_deg = *m.geometry.incl_deg;
  o.sky_pa_deg = m.geometry.pa_disk_deg;  // the sky PA of the receding half (survey_write.hpp)
  o.distance_mpc = m.geometry.distance_mpc;
  o.vsys_kms = 0.0;
  return o;
}

std::size_t count_files(const std::filesystem::path& dir) {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++n;
  return n;
}

void check_same_maps(const twcore::SurveyMaps& s, const twcore::MapSet& m, bool float32) {
  const twcore::MapSet& r = s.maps;
  REQUIRE(r.nx() == m.nx());
  REQUIRE(r.ny() == m.ny());
  // The grid mirrored in x: the centre, and PA_disk -> -PA_disk.
  CHECK_THAT(r.geometry.centre_x_pix, Catch::Matchers::WithinAbs(m.nx() - 1 - m.geometry.centre_x_pix, 1e-9));
  CHECK_THAT(r.geometry.centre_y_pix, Catch::Matchers::WithinAbs(m.geometry.centre_y_pix, 1e-9));
  CHECK_THAT(r.geometry.pa_disk_deg, Catch::Matchers::WithinAbs(-m.geometry.pa_disk_deg, 1e-7));
  CHECK_THAT(r.geometry.spaxel_arcsec, Catch::Matchers::WithinRel(m.geometry.spaxel_arcsec, 1e-9));
  const auto stored = [float32](double v) { return float32 ? static_cast<double>(static_cast<float>(v)) : v; };
  int mismatched = 0;
  for (int iy = 0; iy < m.ny(); ++iy)
    for (int ix = 0; ix < m.nx(); ++ix) {
      const int sx = m.nx() - 1 - ix;
      if (m.valid(ix, iy) != r.valid(sx, iy)) ++mismatched;
      if (!m.valid(ix, iy)) continue;
      if (r.velocity(sx, iy) != stored(m.velocity(ix, iy)) || r.flux(sx, iy) != stored(m.flux(ix, iy))) ++mismatched;
      // 1/sqrt(float32(1/sigma^2)): 2^-24 relative at most, halved by the root.
      if (std::fabs((*r.velocity_err)(sx, iy) / (*m.velocity_err)(ix, iy) - 1.0) > (float32 ? 1e-7 : 0.0))
        ++mismatched;
    }
  CHECK(mismatched == 0);
}

}  // namespace

TEST_CASE("a map set written as MaNGA DAP MAPS reads back as manga-dap, mirrored", "[fits][layout]") {
  twmock_test::ScratchDir dir("layout-dap");
  const twcore::MapSet m = layout_maps();
  twcore::FitsWriteOptions o;
  o.centre_sky = twcore::SkyCoord{150.25, -20.5};
  const auto files = twcore::write_layout(m, dir / "task_000000", twcore::WriteLayout::manga_dap, o);
  REQUIRE(files == std::vector<std::filesystem::path>{dir / "task_000000-MAPS.fits"});
  CHECK(twcore::detect_layout(files[0]) == twcore::MapLayout::manga_dap);
  twcore::SurveyReadOptions ro = sky_options(m);
  ro.distance_mpc.reset();  // SCINPVEL gives the distance back
  const twcore::SurveyMaps s = twcore::read_survey_maps(files[0], ro);
  CHECK(s.layout == twcore::MapLayout::manga_dap);
  CHECK_THAT(s.maps.geometry.distance_mpc, Catch::Matchers::WithinRel(m.geometry.distance_mpc, 1e-9));
  check_same_maps(s, m, true);
  CHECK(count_files(dir.path()) == 1);
}

TEST_CASE("a map set written as an nGIST run reads back as gist, mirrored, exactly", "[fits][layout]") {
  twmock_test::ScratchDir dir("layout-gist");
  const twcore::MapSet m = layout_maps();
  twcore::FitsWriteOptions o;
  o.centre_sky = twcore::SkyCoord{10.0, 45.0};
  const auto files = twcore::write_layout(m, dir / "run", twcore::WriteLayout::gist, o);
  REQUIRE(files.size() == 2);
  for (const auto& f : {files[0], files[1]}) {
    CHECK(twcore::detect_layout(f) == twcore::MapLayout::gist);
    check_same_maps(twcore::read_survey_maps(f, sky_options(m)), m, false);
  }
  check_same_maps(twcore::read_survey_maps(dir.path(), sky_options(m)), m, false);  // the run directory
  CHECK(count_files(dir.path()) == 2);
}

TEST_CASE("write_layout refuses what a survey layout cannot hold, writing nothing", "[fits][layout][input]") {
  twmock_test::ScratchDir dir("layout-refused");
  twcore::MapSet m = layout_maps();
  twcore::FitsWriteOptions sky;
  sky.centre_sky = twcore::SkyCoord{150.25, -20.5};
  CHECK_THROWS_WITH(twcore::write_layout(m, dir / "a", twcore::WriteLayout::manga_dap, {}),
                    Contains("celestial WCS") && Contains("output.ra_deg"));
  twcore::MapSet exact = m;
  exact.velocity_err.reset();
  CHECK_THROWS_WITH(twcore::write_layout(exact, dir / "b", twcore::WriteLayout::gist, sky),
                    Contains("inverse variances") && Contains("velocity_noise_kms"));
  exact = m;
  exact.flux_err.reset();
  CHECK_THROWS_WITH(twcore::write_layout(exact, dir / "c", twcore::WriteLayout::manga_dap, sky),
                    Contains("the flux errors"));
  // Bins whose spaxels keep their own velocities (binning.average: flux).
  twcore::MapSet binned = twmock_test::make_full_mapset(21, 15);
  binned.losvd.reset();
  CHECK_THROWS_WITH(twcore::write_layout(binned, dir / "d", twcore::WriteLayout::gist, sky),
                    Contains("one velocity per bin"));
  CHECK(count_files(dir.path()) == 0);
}
