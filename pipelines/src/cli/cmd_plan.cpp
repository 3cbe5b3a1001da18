// twmock plan CONFIG: what a campaign will hold, write and take before it
// runs (campaign_estimate.hpp); `twmock run --dry-run` prints the same.
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "cli/plan_print.hpp"
#include "pipelines/config_loader.hpp"
#include "pipelines/config_value.hpp"
#include "pipelines/tasks.hpp"
#include "twmock_version.hpp"

namespace pipelines::cli {

std::string megabytes(double bytes) {
  char buf[32];
  std::snprintf(buf, sizeof buf, bytes < 1e8 ? "%.3g MB" : "%.0f MB", bytes / 1e6);
  return buf;
}

void print_estimate(std::FILE* out, const std::string& config, const CampaignEstimate& e, bool json) {
  auto num = [](double v) { return config_text(std::round(v)); };
  if (json) {
    std::string j =
        "{\"config\": " + json_quote(config) + ", \"tasks\": " + std::to_string(e.tasks) +
        ", \"groups\": " + std::to_string(e.groups) + ", \"ranks\": " + std::to_string(e.ranks) +
        ", \"threads\": " + std::to_string(e.threads) +
        ", \"peak_memory_bytes\": " + num(e.peak_memory_bytes) +
        ", \"output_bytes\": " + num(e.output_bytes) + ", \"wall_seconds\": " + config_text(e.wall_seconds) +
        ", \"holds\": {\"particles\": " + num(e.particles) +
        ", \"fine_grid_pixels\": " + num(e.fine_grid_pixels) +
        ", \"jackknife_groups\": " + std::to_string(e.jackknife_groups) +
        ", \"per_thread_bytes\": " + num(e.per_thread_bytes) + ", \"rows_bytes\": " + num(e.rows_bytes) +
        ", \"sample_peak_bytes\": " + num(e.sample_peak_bytes) + "}, \"files\": {";
    bool first = true;
    for (const auto& [name, bytes] : e.file_bytes) {
      j += std::string(first ? "" : ", ") + json_quote(name) + ": " + num(bytes);
      first = false;
    }
    j += "}, \"sample\": {\"groups\": " + std::to_string(e.sampled_groups) +
         ", \"load_seconds\": " + config_text(e.load_seconds) +
         ", \"group_seconds\": " + config_text(e.group_seconds) + ", \"speedup\": " + config_text(e.speedup) +
         "}}\n";
    std::fputs(j.c_str(), out);
    return;
  }
  std::fprintf(out, "twmock plan %s: %zu tasks in %zu groups; %d rank%s x %d thread%s running groups\n",
               config.c_str(), e.tasks, e.groups, e.ranks, e.ranks > 1 ? "s" : "", e.threads,
               e.threads > 1 ? "s" : "");
  std::fprintf(out, "  each rank holds: %s particles (%s), per thread a fine grid of %.0f^2 pixels",
               num(e.particles).c_str(), megabytes(29.0 * e.particles).c_str(),
               std::sqrt(e.fine_grid_pixels));
  if (e.jackknife_groups > 0) std::fprintf(out, " and %d jackknife groups", e.jackknife_groups);
  std::fprintf(out, " (%s); rank 0 the rows, %s\n", megabytes(e.per_thread_bytes).c_str(),
               megabytes(e.rows_bytes).c_str());
  std::fprintf(out, "  peak memory per rank: %s (the sample's peak at one thread: %s)\n",
               megabytes(e.peak_memory_bytes).c_str(), megabytes(e.sample_peak_bytes).c_str());
  std::string files;
  for (const auto& [name, bytes] : e.file_bytes)
    if (bytes >= 0.01 * e.output_bytes) files += (files.empty() ? "" : ", ") + name + " " + megabytes(bytes);
  std::fprintf(out, "  on disk: %s (%s)\n", megabytes(e.output_bytes).c_str(), files.c_str());
  std::fprintf(
      out,
      "  wall time: %.3g s (load %.3g s; %zu groups x %.3g s / %.2f for the cores; sampled %zu groups)\n",
      e.wall_seconds, e.load_seconds, e.groups, e.group_seconds, e.speedup, e.sampled_groups);
}

namespace {

struct PlanArgs {
  std::string config;
  std::vector<std::string> snapshots, sets;
  int ranks = 1, threads = 0;
  bool json = false;
};

}  // namespace

void add_plan_command(CLI::App& app) {
  auto args = std::make_shared<PlanArgs>();
  auto* cmd = app.add_subcommand(
      "plan",
      "Estimate a campaign before running it: its tasks and groups, what each rank holds, its peak memory "
      "per "
      "rank, its size on disk and its wall time (from a few of its views timed here). Writes nothing.");
  cmd->add_option("config", args->config, "YAML config (docs/CONFIG.md)")->required();
  cmd->add_option("--snapshot", args->snapshots, "snapshot file (repeatable), as for twmock run");
  cmd->add_option("--set", args->sets, "override a key, as for twmock run");
  cmd->add_option("--ranks", args->ranks, "MPI ranks the run will have (each holds its own particles)")
      ->check(CLI::Range(1, 1 << 20));
  cmd->add_option("--threads", args->threads, "threads per rank, as twmock run --threads (0: all cores)")
      ->check(CLI::Range(0, max_thread_count()));
  cmd->add_flag("--json", args->json, "print one JSON object (docs/OUTPUTS.md, \"twmock plan\")");
  cmd->callback([args] {
    ConfigOverrides overrides;
    overrides.snapshots = args->snapshots;
    overrides.sets = args->sets;
    const CampaignPlan plan =
        plan_campaign(load_campaign_config(std::filesystem::path(args->config), overrides));
    ExecutorSettings settings;
    settings.version = TWMOCK_VERSION;
    settings.git_hash = TWMOCK_GIT_HASH;
    const CampaignEstimate e = estimate_campaign(plan, settings, {args->ranks, args->threads});
    print_estimate(stdout, args->config, e, args->json);
  });
}

}  // namespace pipelines::cli
