// Noise is paired across a campaign: the tasks of one view that differ only
// in the analysis (here the binning S/N) bin one noise realisation, through
// the real pipeline.
#include <catch2/catch.hpp>
#include <cmath>
#include <map>
#include <set>

#include "pipelines/campaign.hpp"
#include "pipelines/config_loader.hpp"
#include "pipelines/tasks.hpp"
#include "run_support.hpp"
#include "test_support.hpp"
#include "twcore/fits_io.hpp"

using namespace pipelines;

namespace {

CampaignPlan plan_of(const std::vector<std::string>& sets) {
  ConfigOverrides o;
  o.sets = sets;
  return plan_campaign(load_campaign_config(std::nullopt, o));
}

}  // namespace

TEST_CASE("the noise seed hashes the map-making keys only", "[campaign][property]") {
  const auto plan = plan_of({"view.phi_bar=[30, 45]", "observation.binning.target_sn=[0, 200, 400]",
                             "observation.recast=[false, true]", "tw.slit_width_arcsec=[0.8, 1.2]",
                             "tw.footprint=exact"});  // 0.8" = 2 spaxels about a spaxel centre: not aligned
  REQUIRE(plan.tasks.size() == 24);
  std::map<double, std::set<unsigned long long>> seeds;  // phi_bar -> noise seeds of its tasks
  for (const auto& t : plan.tasks) seeds[t.config.view.phi_bar_deg].insert(t.config.observation.noise.seed);
  CHECK(seeds[30.0].size() == 1);
  CHECK(seeds[45.0].size() == 1);
  CHECK(*seeds[30.0].begin() != *seeds[45.0].begin());
  // Keys that make the map do enter it: seeing, the noise model, the model.
  for (const char* key : {"observation.psf.fwhm_arcsec=[1, 2]", "observation.noise.exposure_s=[50, 60]",
                          "model.seed=[1, 2]", "observation.fov_kpc=[20, 24]"}) {
    INFO(key);
    const auto p = plan_of({key});
    CHECK(p.tasks[0].config.observation.noise.seed != p.tasks[1].config.observation.noise.seed);
  }
  CHECK(shapes_noise("view.dpa"));
  CHECK_FALSE(shapes_noise("observation.binning.weighted"));
  CHECK_FALSE(shapes_noise("tw.methods"));
}

TEST_CASE("S/N 0, 200 and 400 tasks of one view observe identical noise", "[campaign][property]") {
  twmock_test::ScratchDir dir("noise-pairing");
  // 2e5 particles give a few hundred bins at S/N 200 on the 24 kpc field.
  const CampaignPlan plan =
      plan_of({"model.n_particles=200000", "view.phi_bar=45", "view.incl=45",
               "observation.binning.target_sn=[0, 200, 400]", "output.maps=true", "tw.methods=[tw_average]"});
  REQUIRE(plan.tasks.size() == 3);
  twmock_test::run_plan(plan, dir / "out");
  const twcore::MapSet raw = twcore::read_maps(dir / "out" / "maps" / "task_000000.fits");
  for (const std::size_t t : {1, 2}) {
    char name[32];
    std::snprintf(name, sizeof name, "task_%06zu.fits", t);
    const twcore::MapSet binned = twcore::read_maps(dir / "out" / "maps" / name);
    REQUIRE(binned.bin_id.has_value());
    REQUIRE(binned.n_bins.value() > 10);
    // A bin's flux is its spaxels' total (docs/BINNING.md), so with the same
    // noise every bin's total equals the unbinned map's sum over its
    // spaxels, and every unbinned spaxel keeps its value. Another
    // realisation differs by the Poisson noise (~1e-2 of a bin's flux at
    // S/N 200 = 1/200 per bin at least); 1e-12 leaves only rounding.
    std::map<int, std::pair<double, double>> sums;  // bin -> (binned total, unbinned total)
    double worst = 0.0;
    for (int iy = 0; iy < raw.ny(); ++iy)
      for (int ix = 0; ix < raw.nx(); ++ix) {
        const int b = (*binned.bin_id)[static_cast<std::size_t>(iy) * raw.nx() + ix];
        if (b < 0) {
          if (raw.valid(ix, iy)) worst = std::max(worst, std::fabs(binned.flux(ix, iy) - raw.flux(ix, iy)));
          continue;
        }
        sums[b].first += binned.flux(ix, iy);
        sums[b].second += raw.flux(ix, iy);
      }
    CHECK(worst == 0.0);
    for (const auto& [b, s] : sums) {
      INFO("task " << t << " bin " << b);
      CHECK_THAT(s.first, Catch::Matchers::WithinAbs(s.second, 1e-12 * std::fabs(s.second) + 1e-300));
    }
  }
}
