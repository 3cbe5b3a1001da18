// observation.instrument presets (docs/INSTRUMENTS.md), their overrides, the
// documented table, and the verdict of the convergence test at the field's
// edge on the built-in galaxy.
#include <catch2/catch.hpp>
#include <fstream>
#include <sstream>

#include "pipelines/config_loader.hpp"
#include "pipelines/instrument_presets.hpp"
#include "pipelines/tasks.hpp"
#include "run_support.hpp"
#include "test_support.hpp"
#include "twcore/error.hpp"

using namespace pipelines;
using Catch::Matchers::Contains;
using Catch::Matchers::WithinRel;

namespace {

CampaignConfig load(const std::vector<std::string>& sets) {
  ConfigOverrides o;
  o.sets = sets;
  return load_campaign_config(std::nullopt, o);
}

}  // namespace

TEST_CASE("a preset sets its keys; a key given in the config keeps its value", "[config]") {
  const RunConfig muse = load({"observation.instrument=MUSE"}).base;
  CHECK(muse.observation.spaxel_arcsec == 0.2);
  CHECK(muse.fov.field.shape == twcore::FovShape::rectangle);
  CHECK(muse.fov.field.width_arcsec == 60.0);
  CHECK(muse.fov.field.height_arcsec == 60.0);
  // R = 3000 (Table 1): sigma = c / (2.3548 R) = 42.44 km/s; noise sigma / 10.
  CHECK_THAT(muse.observation.noise.velocity_noise_kms, WithinRel(4.2436, 1e-4));
  // 1.2" lies halfway between 5 and 7 spaxels of 0.2": the narrower, 5.
  CHECK_THAT(muse.tw.slit_width_arcsec, WithinRel(1.0, 1e-12));
  CHECK_THAT(preset_slit_width_arcsec(0.5), WithinRel(1.5, 1e-12));  // 3 spaxels
  CHECK_THAT(preset_slit_width_arcsec(2.0), WithinRel(2.0, 1e-12));  // at least 1
  // An override given before or after the preset wins either way.
  for (const auto& sets :
       {std::vector<std::string>{"observation.spaxel_arcsec=0.4", "observation.instrument=MUSE"},
        std::vector<std::string>{"observation.instrument=MUSE", "observation.spaxel_arcsec=0.4"}}) {
    const RunConfig c = load(sets).base;
    CHECK(c.observation.spaxel_arcsec == 0.4);
    CHECK(c.fov.field.width_arcsec == 60.0);
  }
  // Swept: each task gets its preset, the override still wins, and the
  // resolved config lists each preset key per instrument.
  const CampaignConfig swept =
      load({"observation.instrument=[SAMI, MaNGA-127]", "observation.psf.fwhm_arcsec=1.5"});
  const CampaignPlan plan = plan_campaign(swept);
  REQUIRE(plan.tasks.size() == 2);
  CHECK(plan.tasks[0].config.fov.field.shape == twcore::FovShape::circle);
  CHECK(plan.tasks[1].config.fov.field.width_arcsec == 32.5);
  CHECK(plan.tasks[1].config.observation.spaxel_arcsec == 2.0);
  CHECK(plan.tasks[1].config.observation.psf.fwhm_arcsec == 1.5);
  CHECK_THAT(swept.resolved_yaml(), Contains("spaxel_arcsec: [1.6, 2]"));
  CHECK_THAT(swept.resolved_yaml(), Contains("fwhm_arcsec: 1.5"));
}

TEST_CASE("bad instrument keys are refused with the key and the value", "[config][input]") {
  CHECK_THROWS_WITH(load({"observation.instrument=MUSEE"}),
                    Contains("observation.instrument = MUSEE") && Contains("did you mean 'MUSE'"));
  CHECK_THROWS_WITH(plan_campaign(load({"observation.fov.shape=circle"})),
                    Contains("observation.fov.width_arcsec > 0"));
  CHECK_THROWS_WITH(plan_campaign(load({"observation.instrument=MaNGA-primary"})),
                    Contains("observation.fov.size_re = 1.5: needs Re"));
}

TEST_CASE("docs/INSTRUMENTS.md lists every preset with its values and area", "[config]") {
  // The table's rows: | `name` | kind | spaxel | shape | size | area | PSF | sigma | noise | source |
  std::ifstream in(twmock_test::source_path("docs/INSTRUMENTS.md"));
  REQUIRE(in);
  std::map<std::string, std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("| `", 0) != 0) continue;
    std::vector<std::string> cells;
    std::stringstream ss(line.substr(1));
    for (std::string cell; std::getline(ss, cell, '|');) {
      const auto a = cell.find_first_not_of(" `"), b = cell.find_last_not_of(" `");
      cells.push_back(a == std::string::npos ? "" : cell.substr(a, b - a + 1));
    }
    rows[cells[0]] = cells;
  }
  for (const InstrumentPreset& p : instrument_presets()) {
    INFO(p.name);
    REQUIRE(rows.count(p.name));
    const auto& r = rows[p.name];
    REQUIRE(r.size() >= 9);
    CHECK(r[1] == p.kind);
    CHECK_THAT(std::stod(r[2]), WithinRel(p.spaxel_arcsec, 1e-9));
    CHECK(r[3] == twcore::to_string(p.shape));
    CHECK_THAT(std::stod(r[6]), WithinRel(p.psf_fwhm_arcsec, 1e-9));
    // sigma and the noise are printed to 3 significant digits.
    CHECK_THAT(std::stod(r[7]), WithinRel(p.sigma_kms, 5e-3));
    CHECK_THAT(std::stod(r[8]), WithinRel(preset_velocity_noise_kms(p.sigma_kms), 5e-3));
    if (!p.size_re) {
      // The area in arcsec^2 (4 significant digits), of the footprint the preset applies.
      const RunConfig c = load({"observation.instrument=" + p.name}).base;
      CHECK_THAT(std::stod(r[5]), WithinRel(c.fov.field.area_arcsec2(), 1e-3));
    }
  }
}

TEST_CASE("a field below 1.3 Re on the built-in galaxy is flagged unconverged", "[campaign][physics]") {
  // SAMI's survey covers 1 Re, MaNGA's secondary sample 2.5 Re (Table 2). On
  // the built-in galaxy (Re = 3.2 kpc) Omega_p still changes by ~10% over
  // the outer quarter of 1 Re slits and by < 1% at 2.3 Re (docs/INSTRUMENTS.md,
  // measured at phi_bar = i = 45 deg, 100 Mpc); the default tolerance is 2%.
  twmock_test::ScratchDir dir("instruments-verdict");
  const CampaignPlan plan = plan_campaign(
      load({"snapshot.re_kpc=intrinsic", "view.phi_bar=45", "view.incl=45",
            "observation.instrument=[SAMI-survey, MaNGA-secondary]", "tw.methods=[tw_average]"}));
  twmock_test::run_plan(plan, dir / "out");
  const auto rows = twmock_test::read_csv(dir / "out" / "results.csv");
  REQUIRE(rows.size() == 2);
  CHECK(rows[0].at("observation.instrument") == "SAMI-survey");
  CHECK(rows[0].at("status") == "flagged");
  CHECK_THAT(rows[0].at("reason"), Contains("not converged inside the field"));
  CHECK(rows[1].at("observation.instrument") == "MaNGA-secondary");
  CHECK_THAT(rows[1].at("reason"), !Contains("field of view"));
  CHECK_THAT(std::stod(rows[1].at("rel_error")), Catch::Matchers::WithinAbs(0.0, 0.1));
}
