// libFuzzer target: the config loader and the planner. The input is a YAML
// config, optionally followed by a NUL and --set overrides, one per line.
// Expected rejections are twcore::Error; anything else (another exception,
// a crash, a hang, a large allocation) is a finding.
#include <string>

#include "fuzz_support.hpp"
#include "pipelines/config_loader.hpp"
#include "pipelines/tasks.hpp"
#include "twcore/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::size_t nul = text.find('\0');
  pipelines::ConfigOverrides overrides;
  if (nul != std::string::npos) {
    std::size_t at = nul + 1;
    while (at < text.size() && overrides.sets.size() < 8) {
      const std::size_t nl = text.find('\n', at);
      overrides.sets.push_back(text.substr(at, nl == std::string::npos ? std::string::npos : nl - at));
      at = nl == std::string::npos ? text.size() : nl + 1;
    }
  }
  const std::string yaml = text.substr(0, nul);
  const auto path =
      fuzz::input_file(reinterpret_cast<const std::uint8_t*>(yaml.data()), yaml.size(), "config.yaml");
  try {
    const pipelines::CampaignConfig config = pipelines::load_campaign_config(path, overrides);
    (void)config.resolved_yaml();
    // Planning a large campaign is slow, not wrong: the caps are tested elsewhere.
    if (config.task_count() <= 64) {
      const pipelines::CampaignPlan plan = pipelines::plan_campaign(config);
      (void)plan.config.resolved_json();
    }
  } catch (const twcore::Error&) {
  }
  return 0;
}
