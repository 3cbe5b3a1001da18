// The loader's bounds agree with the libraries' validate() (the authority):
// every value the loader accepts for a key passes planning and runs; the
// keys whose bounds once disagreed are pinned one by one. And the model keys
// documented in docs/MODEL.md are config keys.
#include <catch2/catch.hpp>

#include "pipelines/campaign.hpp"
#include "pipelines/config_loader.hpp"
#include "pipelines/config_schema.hpp"
#include "pipelines/tasks.hpp"
#include "run_support.hpp"
#include "test_support.hpp"
#include "twcore/error.hpp"

using namespace pipelines;
using Catch::Matchers::Contains;

namespace {

CampaignConfig load(const std::vector<std::string>& sets) {
  ConfigOverrides o;
  o.sets = sets;
  return load_campaign_config(std::nullopt, o);
}

// Values around every bound a key has or might have: 0, +-1, the angle
// limits, the integer limits, and far out.
const std::vector<std::string> probes = {
    "-1e12", "-1e4", "-360.5", "-360", "-180.5", "-180",  "-90.5",   "-90",   "-89.9", "-1",
    "-1e-9", "0",    "1e-9",   "0.5",  "0.999",  "1",     "1.5",     "1.999", "2",     "29.9",
    "30",    "30.1", "89.9",   "90",   "90.5",   "179.9", "180",     "180.5", "360",   "360.5",
    "999",   "1000", "1001",   "1e4",  "10001",  "1e6",   "1000001", "1e10",  "1e12"};

}  // namespace

TEST_CASE("every number the loader accepts passes the libraries' validate() when planned",
          "[config][input]") {
  // Keys whose limits are cross-checks against another key: a probe may
  // break that other key's rule (r_inner beyond r_outer, a fine pixel larger
  // than the spaxel, a grid too large for memory), and planning then names
  // the pair. Each is listed with the rule it checks.
  const std::vector<std::pair<std::string, std::string>> cross = {
      {"model.spiral.r_inner_kpc", "r_outer_kpc"},        // r_outer > r_inner
      {"model.spiral.r_outer_kpc", "r_inner_kpc"},        //
      {"model.outer_m2.amplitude", "1 - bar_amplitude"},  // bar + outer m = 2 < 1 where they overlap
      {"model.outer_m2.r_inner_kpc", "r_outer_kpc"},      // r_outer > r_inner
      {"model.outer_m2.r_outer_kpc", "r_inner_kpc"},      //
      {"observation.fov_kpc", "fine grid"},               // the grid must fit in memory
      {"observation.spaxel_arcsec", "fine grid"},         //   (16384 fine pixels per side)
      {"observation.distance_mpc", "fine grid"},          //
      {"observation.fine_pixel_pc", "fine grid"},         //
      {"observation.psf.fwhm_arcsec", "fine grid"},       //
      {"observation.cube.channel_kms", "4096 channels"},  // channels x spaxels memory
      {"observation.cube.v_max_kms", "4096 channels"},    //
      {"tw.pa_scan.dpa_min_deg", "min <= max"},           // the scan range
      {"tw.pa_scan.dpa_max_deg", "min <= max"},           //
      {"tw.pa_scan.step_deg", "1e5 trials"},              //
      {"output.ra_deg", "give both"},                     // the sky centre: both or neither
      {"output.dec_deg", "give both"},                    //
      {"view.pa_disk", "major axis on X_grid"},           // aligned slits: the major axis on a grid axis
      {"tw.slit_width_arcsec", "cannot tile"},            // aligned slits: whole spaxel rows
      {"observation.spaxel_arcsec", "cannot tile"},       //
  };
  int n_probed = 0;
  for (const Field& f : config_schema()) {
    if (f.type.rfind("number", 0) != 0 && f.type.rfind("integer", 0) != 0) continue;
    for (const auto& v : probes) {
      CampaignConfig c;
      try {
        c = load({f.path + "=" + v});
      } catch (const twcore::ConfigError&) {
        continue;  // rejected by the loader, with the key and line: fine
      }
      ++n_probed;
      INFO(f.path << " = " << v);
      std::string message;
      try {
        (void)plan_campaign(c);
      } catch (const twcore::ConfigError& e) {
        message = e.what();
      }
      if (message.empty()) continue;
      // Only a cross-key rule of this key may reject what the loader accepted.
      CAPTURE(message);
      CHECK(std::any_of(cross.begin(), cross.end(), [&](const auto& p) {
        return p.first == f.path && message.find(p.second) != std::string::npos;
      }));
    }
  }
  CHECK(n_probed > 500);  // the probe really covered the schema
}

TEST_CASE("bounds that once disagreed: the loader now says what validate() says", "[config][input]") {
  auto rejected = [](const std::string& set, const std::string& rule) {
    INFO(set);
    CHECK_THROWS_WITH(load({set}), Contains(rule));
  };
  auto accepted = [](const std::string& set) {
    INFO(set);
    CHECK_NOTHROW(plan_campaign(load({set})));
  };
  // PsfOptions::validate: FWHM in [0, 30] arcsec, Moffat beta in [2, 1000].
  rejected("observation.psf.fwhm_arcsec=31", "must be in [0, 30]");
  accepted("observation.psf.fwhm_arcsec=30");
  rejected("observation.psf.beta=1.5", "must be in [2, 1000]");
  rejected("observation.psf.beta=1001", "must be in [2, 1000]");
  accepted("observation.psf.beta=2");
  // GalaxyModelParams::validate: a razor-thin disk, leading arms.
  accepted("model.scale_height_kpc=0");
  accepted("model.spiral.pitch_deg=-20");
  rejected("model.spiral.pitch_deg=0", "not 0");
  rejected("model.spiral.pitch_deg=90", "in (-90, 90)");
  // TwOptions::validate: at most 1e4 slit pairs, tolerance below 1, non-zero offsets.
  rejected("tw.n_slit_pairs=10001", "in [0, 10000]");
  rejected("tw.convergence.tolerance=1", "in (0, 1)");
  rejected("tw.slits=[0.4, 0]", "tw.slits[1] = 0");
  // A field too large for memory is refused when the campaign is planned,
  // before any output exists, naming the keys.
  CHECK_THROWS_WITH(plan_campaign(load({"observation.fov_kpc=1e4"})), Contains("fov_kpc"));
}

TEST_CASE("the streaming keys of docs/MODEL.md are config keys", "[config]") {
  const auto c = load({"model.bar_streaming=1.5", "model.spiral.streaming=0.5"});
  CHECK(c.base.model.bar_streaming == 1.5);
  CHECK(c.base.model.spiral.streaming == 0.5);
  // And sweepable, as any number.
  CHECK(load({"model.bar_streaming=[0, 1, 2]"}).task_count() == 3);
  // GalaxyModelParams::validate's cross-check: streaming needs the bar inside r_max.
  CHECK_THROWS_WITH(plan_campaign(load({"model.bar_streaming=1", "model.r_max_kpc=4"})),
                    Contains("bar_half_length_kpc"));
}

TEST_CASE("views the loader accepts run: any phi_bar, i up to 180", "[config][campaign]") {
  twmock_test::ScratchDir dir("config-views");
  ConfigOverrides o;
  o.sets = {"model.n_particles=20000", "view.phi_bar=[-30, 200]", "view.incl=[135, 180]"};
  const CampaignPlan plan = plan_campaign(load_campaign_config(std::nullopt, o));
  REQUIRE_NOTHROW(twmock_test::run_plan(plan, dir / "out"));
  const auto rows = twmock_test::read_csv(dir / "out" / "results.csv");
  REQUIRE(rows.size() == 8);  // 4 views x 2 methods
  for (const auto& r : rows) {
    INFO(r.at("phi_bar") << " " << r.at("incl") << " " << r.at("reason"));
    // i = 135 is measured (the disk seen from below); i = 180 is face-on from
    // below, undefined with a reason, never an error.
    if (r.at("incl") == "135") {
      CHECK(r.at("status") != "undefined");
    } else {
      CHECK(r.at("status") == "undefined");
    }
  }
}

TEST_CASE("model.kind response runs through the pipeline", "[config][campaign]") {
  twmock_test::ScratchDir dir("config-response");
  ConfigOverrides o;
  o.sets = {"model.kind=response", "model.n_particles=20000", "view.phi_bar=45", "view.incl=45",
            "tw.methods=[tw_average]"};
  const CampaignPlan plan = plan_campaign(load_campaign_config(std::nullopt, o));
  REQUIRE(plan.tasks.size() == 1);
  CHECK(plan.tasks[0].omega_true == 36.3);  // the bar potential's pattern speed
  REQUIRE_NOTHROW(twmock_test::run_plan(plan, dir / "out"));
  const auto rows = twmock_test::read_csv(dir / "out" / "results.csv");
  REQUIRE(rows.size() == 1);
  CHECK(rows[0].at("status") != "undefined");
  // The kinematic model's keys that do not apply are refused, not ignored.
  CHECK_THROWS_WITH(plan_campaign(load({"model.kind=response", "model.spiral.enabled=true"})),
                    Contains("must be false when model.kind = response"));
}
