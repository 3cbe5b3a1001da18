// Every shipped config parses, validates, expands, and runs end to end: two
// corner tasks of each (every sweep axis at its first value, then at its
// last) through the real pipeline on a small built-in galaxy.
#include <catch2/catch.hpp>
#include <filesystem>

#include "pipelines/campaign.hpp"
#include "pipelines/config_loader.hpp"
#include "pipelines/executor.hpp"
#include "pipelines/tasks.hpp"
#include "test_support.hpp"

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
    a.labels = {a.labels[k]};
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
      pipelines::RunOptions run;
      run.quiet = true;
      run.out_dir = dir / (f.stem().string() + "-" + std::to_string(which));
      pipelines::ExecutorSettings settings;
      settings.out_dir = run.out_dir;
      settings.measure_fft = false;  // FFTW_ESTIMATE: no planning time in a unit test
      REQUIRE_NOTHROW(
          pipelines::run_campaign(plan, pipelines::make_pipeline_executor_factory(settings), run));
      const auto rows = twmock_test::read_csv(run.out_dir / "results.csv");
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
      CHECK(std::filesystem::exists(run.out_dir / "manifest.json"));
    }
  }
}

TEST_CASE("the orientation grid has the paper's 703 views", "[config]") {
  const auto c =
      pipelines::load_campaign_config(twmock_test::source_path("configs/paper/orientation_grid.yaml"), {});
  CHECK(c.task_count() == 37 * 19);
}
