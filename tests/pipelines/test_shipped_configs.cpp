// Every shipped config parses, validates, expands, and runs end to end: two
// corner tasks of each (every sweep axis at its first value, then at its
// last) through the real pipeline on a small built-in galaxy.
#include <catch2/catch.hpp>
#include <filesystem>

#include "mock/galaxy_model.hpp"
#include "pipelines/campaign.hpp"
#include "pipelines/config_loader.hpp"
#include "pipelines/tasks.hpp"
#include "run_support.hpp"
#include "test_support.hpp"
#include "twcore/tw_method.hpp"

namespace {

std::vector<std::filesystem::path> shipped_configs() {
  std::vector<std::filesystem::path> files = {twmock_test::source_path("configs/quickstart.yaml")};
  for (const auto& e : std::filesystem::directory_iterator(twmock_test::source_path("configs/paper")))
    if (e.path().extension() == ".yaml") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

// The config with every sweep axis cut to its first (corner 0) or last
// (corner 1) value: one task.
pipelines::CampaignConfig corner(pipelines::CampaignConfig c, int which) {
  for (auto& a : c.axes) {
    const std::size_t k = which == 0 ? 0 : a.values.size() - 1;
    a.values = {a.values[k]};
  }
  return c;
}

}  // namespace

TEST_CASE("shipped configs load and expand", "[config][input]") {
  const auto files = shipped_configs();
  REQUIRE(files.size() >= 11);  // quickstart + the ten experiments of the paper
  for (const auto& f : files) {
    INFO(f.string());
    const auto c = pipelines::load_campaign_config(f, {});
    CHECK(c.task_count() >= 1);
    // Planning runs the libraries' own validate() on every task.
    CHECK_NOTHROW(pipelines::plan_campaign(c));
  }
}

TEST_CASE("every shipped config runs end to end: its two corner tasks on a small galaxy",
          "[config][campaign]") {
  twmock_test::ScratchDir dir("shipped-configs");
  for (const auto& f : shipped_configs()) {
    for (const int which : {0, 1}) {
      INFO(f.filename().string() << ", corner " << which);
      pipelines::CampaignConfig c = corner(pipelines::load_campaign_config(f, {}), which);
      // A small realisation keeps each run to a fraction of a second; every
      // other key (field, seeing, binning, slits) is the config's own.
      c.base.model.n_particles = 20000;
      const pipelines::CampaignPlan plan = pipelines::plan_campaign(c);
      REQUIRE(plan.tasks.size() == 1);
      const auto out = dir / (f.stem().string() + "-" + std::to_string(which));
      REQUIRE_NOTHROW(twmock_test::run_plan(plan, out));
      const auto rows = twmock_test::read_csv(out / "results.csv");
      REQUIRE(rows.size() == c.base.tw.methods.size());
      for (const auto& r : rows) {
        // Defined or not, every row says what it is; an undefined or flagged
        // row says why.
        const std::string status = r.at("status");
        CAPTURE(status, r.at("reason"));
        CHECK((status == "ok" || status == "flagged" || status == "undefined"));
        if (status != "ok") CHECK_FALSE(r.at("reason").empty());
        if (status != "undefined") CHECK_FALSE(r.at("omega_p").empty());
      }
      CHECK(std::filesystem::exists(out / "manifest.json"));
    }
  }
}

TEST_CASE("the orientation grid has the paper's 703 views", "[config]") {
  const auto c =
      pipelines::load_campaign_config(twmock_test::source_path("configs/paper/orientation_grid.yaml"), {});
  CHECK(c.task_count() == 37 * 19);
}

TEST_CASE("slit_selection.yaml's galaxy has the spiral that biases the outer slits (Sect. 4.2)", "[config]") {
  // Analytic (noise-free) maps of the config's own model at phi_bar 45, i 45:
  // inner slits give Omega_b, and adding the outer slits pulls the mean
  // toward Omega_s = 20.7 (paper Fig. 8: all slits > 5% low).
  const auto c =
      pipelines::load_campaign_config(twmock_test::source_path("configs/paper/slit_selection.yaml"), {});
  REQUIRE(c.base.model.spiral.enabled);
  const mock::GalaxyModel model(c.base.model);
  mock::AnalyticGrid grid;
  grid.nx = grid.ny = 105;  // the config's 20 kpc field
  const twcore::MapSet maps = model.analytic_maps(mock::ViewParams{45.0, 45.0, 90.0, 0.0}, grid);
  auto omega = [&](twcore::SlitSelection which) {
    twcore::TwOptions tw = c.base.tw;
    tw.slits = which;
    tw.methods = {twcore::TwMethod::tw_average};
    tw.phi_bar_deg = 45.0;
    return twcore::measure_tw(maps, tw).method("tw_average")->omega_p.value();
  };
  const double inner = omega(twcore::SlitSelection::inner);
  const double all = omega(twcore::SlitSelection::all);
  CAPTURE(inner, all);
  const double omega_b = c.base.model.omega_bar_kms_kpc;
  // The arms (5-12 kpc) also reach the ends of the inner slits, so even the
  // inner mean is a TW-weighted mix (docs/MODEL.md, Eq. 4): measured -0.4%;
  // 5% is the paper's own inner-slit bias. All slits: measured -31%.
  CHECK_THAT(inner, Catch::Matchers::WithinRel(omega_b, 0.05));
  CHECK(all < 0.95 * omega_b);
}
