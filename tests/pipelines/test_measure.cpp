// twmock measure: on a FITS map set written by the tests it reproduces the
// in-memory TW result exactly; bad files give one clear line and exit 1.
#include <fitsio.h>

#include <catch2/catch.hpp>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "mock/galaxy_model.hpp"
#include "test_measure_support.hpp"
#include "test_support.hpp"
#include "twcore/fits_io.hpp"
#include "twcore/tw_method.hpp"

namespace {

using twmock_test::read_csv;
using twmock_test::Run;
using twmock_test::slurp;
using twmock_test::twmock;

twcore::MapSet model_maps() {
  mock::GalaxyModelParams p;
  const mock::GalaxyModel model(p);
  mock::ViewParams view;
  mock::AnalyticGrid grid;
  grid.nx = grid.ny = 61;
  return model.analytic_maps(view, grid);
}

void check(int status) { REQUIRE(status == 0); }

}  // namespace

TEST_CASE("twmock measure on a written FITS map set reproduces the in-memory result exactly",
          "[measure][differential]") {
  twmock_test::ScratchDir dir("measure");
  const twcore::MapSet maps = model_maps();
  twcore::write_maps(maps, dir / "maps.fits");
  const Run r = twmock("measure " + (dir / "maps.fits").string() + " --out " + (dir / "out").string(), dir);
  INFO(r.out << r.err);
  REQUIRE(r.code == 0);
  // The command's defaults are TwOptions' (aligned at PA 90), with TW
  // averaging and fitting: no MK, as the maps carry no LOSVD cube.
  twcore::TwOptions o;
  o.methods = {twcore::TwMethod::tw_average, twcore::TwMethod::tw_fit};
  const twcore::TwResult mem = twcore::measure_tw(maps, o);
  const auto results = read_csv(dir / "out" / "results.csv");
  REQUIRE(results.size() == mem.methods.size());
  for (std::size_t k = 0; k < results.size(); ++k) {
    const auto& m = mem.methods[k];
    CHECK(results[k].at("method") == m.name);
    CHECK(results[k].at("status") == twcore::to_string(m.status));
    if (m.omega_p) {
      // Printed with the shortest round-trip digits: equal, not merely close.
      CHECK(std::strtod(results[k].at("omega_p").c_str(), nullptr) == *m.omega_p);
    } else {
      CHECK(results[k].at("omega_p").empty());
      CHECK_FALSE(results[k].at("reason").empty());
    }
    CHECK(std::strtod(results[k].at("xc").c_str(), nullptr) == mem.xc_vsys.xc_kpc);
    CHECK(std::strtod(results[k].at("vsys").c_str(), nullptr) == mem.xc_vsys.vsys_kms);
  }
  const auto slits = read_csv(dir / "out" / "slits.csv");
  REQUIRE(slits.size() == mem.slits.size());
  for (std::size_t k = 0; k < slits.size(); ++k) {
    CHECK(std::strtod(slits[k].at("offset_arcsec").c_str(), nullptr) == mem.slits[k].spec.offset_arcsec);
    CHECK(std::strtod(slits[k].at("sum_sigma").c_str(), nullptr) == mem.slits[k].sum_sigma);
    if (mem.slits[k].omega_p)
      CHECK(std::strtod(slits[k].at("omega_p").c_str(), nullptr) == *mem.slits[k].omega_p);
  }
  CHECK(slurp(dir / "out" / "results.csv").find("nan") == std::string::npos);
  CHECK(r.out.find("tw_average") != std::string::npos);
}

TEST_CASE("command-line values override the header's", "[measure]") {
  twmock_test::ScratchDir dir("measure-override");
  twcore::MapSet maps = model_maps();
  twcore::write_maps(maps, dir / "maps.fits");
  const Run r = twmock("measure " + (dir / "maps.fits").string() +
                           " --incl 30 --slit-width 0.4 --methods tw_average --out " + (dir / "out").string(),
                       dir);
  REQUIRE(r.code == 0);
  maps.geometry.incl_deg = 30.0;
  twcore::TwOptions o;
  o.slit_width_arcsec = 0.4;
  o.methods = {twcore::TwMethod::tw_average};
  const auto results = read_csv(dir / "out" / "results.csv");
  REQUIRE(results.size() == 1);
  CHECK(std::strtod(results[0].at("omega_p").c_str(), nullptr) ==
        *twcore::measure_tw(maps, o).method("tw_average")->omega_p);
}

TEST_CASE("bad map files give one clear line, exit 1 and no output", "[measure][input]") {
  twmock_test::ScratchDir dir("measure-bad");
  const twcore::MapSet maps = model_maps();

  SECTION("no VEL extension") {
    const auto path = dir / "novel.fits";
    twcore::write_maps(maps, path);
    fitsfile* f = nullptr;
    int status = 0;
    fits_open_file(&f, path.c_str(), READWRITE, &status);
    char name[] = "VEL";
    fits_movnam_hdu(f, ANY_HDU, name, 0, &status);
    fits_delete_hdu(f, nullptr, &status);
    fits_close_file(f, &status);
    check(status);
    const Run r = twmock("measure " + path.string() + " --out " + (dir / "out").string(), dir);
    CHECK(r.code == 1);
    INFO(r.err);
    CHECK(r.err.find("VEL") != std::string::npos);
    CHECK(r.err.find("novel.fits") != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(dir / "out" / "results.csv"));
  }
  SECTION("mismatched shapes") {
    const auto path = dir / "shapes.fits";
    fitsfile* f = nullptr;
    int status = 0;
    fits_create_file(&f, path.c_str(), &status);
    long no_axes[2] = {0, 0};
    fits_create_img(f, DOUBLE_IMG, 0, no_axes, &status);
    double incl = 45.0;
    char incl_key[] = "INCL";
    fits_update_key(f, TDOUBLE, incl_key, &incl, nullptr, &status);
    for (const auto& [extname, nx] : {std::pair<const char*, long>{"FLUX", 10}, {"VEL", 12}}) {
      long axes[2] = {nx, 10};
      fits_create_img(f, DOUBLE_IMG, 2, axes, &status);
      std::vector<double> zeros(static_cast<std::size_t>(nx * 10), 1.0);
      fits_write_img(f, TDOUBLE, 1, nx * 10, zeros.data(), &status);
      char key[] = "EXTNAME";
      char value[16];
      std::snprintf(value, sizeof(value), "%s", extname);
      fits_update_key(f, TSTRING, key, value, nullptr, &status);
    }
    fits_close_file(f, &status);
    check(status);
    const Run r = twmock("measure " + path.string() + " --out " + (dir / "out").string(), dir);
    CHECK(r.code == 1);
    INFO(r.err);
    CHECK(r.err.find("shapes.fits") != std::string::npos);
    CHECK((r.err.find("12") != std::string::npos && r.err.find("10") != std::string::npos));
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK_FALSE(std::filesystem::exists(dir / "out" / "results.csv"));
  }
  SECTION("no inclination anywhere") {
    twcore::MapSet m = maps;
    m.geometry.incl_deg.reset();
    m.provenance.incl_deg.reset();
    const auto path = dir / "noincl.fits";
    twcore::write_maps(m, path);
    const Run r = twmock("measure " + path.string() + " --out " + (dir / "out").string(), dir);
    CHECK(r.code == 1);
    INFO(r.err);
    CHECK(r.err.find("no inclination") != std::string::npos);
    CHECK(r.err.find("--incl") != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(dir / "out" / "results.csv"));
    CHECK(twmock("measure " + path.string() + " --incl 45 --out " + (dir / "out").string(), dir).code == 0);
  }
}

TEST_CASE("--pa-scan on a mock whose rows tile: auto takes the exact footprint the trial axes need",
          "[measure][pa_scan]") {
  twmock_test::ScratchDir dir("measure-pa-scan");
  twcore::write_maps(model_maps(), dir / "maps.fits");
  const Run r =
      twmock("measure " + (dir / "maps.fits").string() + " --pa-scan --out " + (dir / "out").string(), dir);
  INFO(r.out << r.err);
  REQUIRE(r.code == 0);
  CHECK(r.out.find("footprint exact (auto: the PA scan turns the slits off the rows)") != std::string::npos);
  CHECK(read_csv(dir / "out" / "pa_scan.csv").size() == 21);  // dPA = -10..10 step 1
}
