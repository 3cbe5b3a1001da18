#pragma once
// Runs a campaign plan through the real pipeline into `out_dir`, quietly and
// with FFTW_ESTIMATE plans (no planning time in unit tests).
#include <filesystem>

#include "pipelines/campaign.hpp"
#include "pipelines/executor.hpp"

namespace twmock_test {

inline pipelines::RunSummary run_plan(const pipelines::CampaignPlan& plan,
                                      const std::filesystem::path& out_dir) {
  pipelines::RunOptions run;
  run.quiet = true;
  run.out_dir = out_dir;
  pipelines::ExecutorSettings settings;
  settings.out_dir = out_dir;
  settings.measure_fft = false;
  return pipelines::run_campaign(plan, pipelines::make_pipeline_executor_factory(settings), run);
}

}  // namespace twmock_test
