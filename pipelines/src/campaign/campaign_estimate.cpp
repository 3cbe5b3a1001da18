// The estimate of a campaign's memory, disk and time (campaign_estimate.hpp)
// from a sample of its groups run here. The scaling rules and how well they
// hold are in docs/PERFORMANCE.md, "Planning a campaign".
#include "campaign_estimate.hpp"

#include <stdlib.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <thread>

#include "mock/threads.hpp"
#include "particle_cache.hpp"
#include "runner_detail.hpp"
#include "twcore/error.hpp"

namespace pipelines {
namespace {

namespace fs = std::filesystem;

// A fresh directory under TMPDIR for what the sample writes (maps/,
// intrinsic/), removed with everything in it.
struct ScratchDir {
  fs::path path;
  ScratchDir() {
    std::string pattern = (fs::temp_directory_path() / "twmock-plan-XXXXXX").string();
    if (!::mkdtemp(pattern.data()))
      throw twcore::InputError(pattern + ": cannot make a temporary directory for the plan's sample");
    path = pattern;
  }
  ~ScratchDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

double bytes_under(const fs::path& dir) {
  double n = 0.0;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return 0.0;
  for (fs::recursive_directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
    if (it->is_regular_file(ec)) n += static_cast<double>(it->file_size(ec));
  return n;
}

// This process's peak resident set (VmHWM), 0 where /proc is not there.
double peak_rss_bytes() {
  std::ifstream in("/proc/self/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("VmHWM:", 0) == 0) return 1024.0 * std::strtod(line.c_str() + 6, nullptr);
  return 0.0;
}

// Bytes of one CSV line of these cells as twcore's writer writes it (a cell
// with a comma, a quote or a line break quoted, its quotes doubled).
double csv_line_bytes(const std::vector<std::string>& cells) {
  double n = static_cast<double>(cells.size());  // the commas and the newline
  for (const std::string& c : cells) {
    n += static_cast<double>(c.size());
    if (c.find_first_of(",\"\n\r") != std::string::npos)
      n += 2.0 + static_cast<double>(std::count(c.begin(), c.end(), '"'));
  }
  return n;
}

std::string source_key(const RunConfig& c) {
  return c.uses_model() ? "model " + std::to_string(c.model.n_particles) + " " + std::to_string(c.model.seed)
                        : c.snapshot.path;
}

// The measured speed-up of group work over P cores (docs/PERFORMANCE.md:
// 2 threads 1.8-2.0x, 2 ranks of 1 thread 1.8-1.9x after the load): 0.9 per
// added core. Within one group (fewer groups than threads) the stages thread
// less well; 0.5 per added core is assumed, not measured.
double speedup(double cores, bool across_groups) { return 1.0 + (across_groups ? 0.9 : 0.5) * (cores - 1.0); }

}  // namespace

CampaignEstimate estimate_campaign(const CampaignPlan& plan, const ExecutorSettings& settings,
                                   const EstimateOptions& options) {
  CampaignEstimate e;
  e.tasks = plan.tasks.size();
  e.groups = plan.groups.size();
  e.ranks = std::max(1, options.ranks);
  if (plan.groups.empty()) return e;

  // What every group holds, from the plan and the sources' headers.
  std::map<std::string, double> sources;
  for (const TaskGroup& g : plan.groups) {
    const RunConfig& c = plan.tasks[g.first].config;
    const std::string key = source_key(c);
    if (!sources.count(key)) sources[key] = ParticleCache::check(c);
    std::vector<mock::PsfOptions> psfs;
    for (std::size_t k = g.first; k < g.last; ++k) {
      psfs.push_back(plan.tasks[k].config.observation.psf);
      e.jackknife_groups = std::max(e.jackknife_groups, plan.tasks[k].config.tw.uncertainty.particle_groups);
    }
    const double n = mock::make_fine_grid(c.observation, psfs).n_fine();
    e.fine_grid_pixels = std::max(e.fine_grid_pixels, n * n);
  }
  std::vector<double> counts;
  for (const auto& [key, n] : sources) counts.push_back(n);
  std::sort(counts.rbegin(), counts.rend());
  e.particles = counts[0];

  // The sample: groups spread over the plan, after one warm-up group (the
  // source's load, its truth, the first plans and page faults: paid once).
  ScratchDir scratch;
  ExecutorSettings sample_settings = settings;
  sample_settings.out_dir = scratch.path;
  const ExecutorFactory factory = make_pipeline_executor_factory(sample_settings);
  std::unique_ptr<TaskExecutor> executor = factory();
  detail::check_inputs(plan, *executor);
  // Rounds of 3 groups at 1/6, 3/6, 5/6 of the plan, then shifted (1/12,
  // ...), until the sample has taken min_sample_seconds (a few load spikes of
  // a shared machine average out) or has max_sample_groups.
  const std::size_t per_round = std::min<std::size_t>(3, e.groups);
  auto round_groups = [&](std::size_t r) {
    static const double offsets[] = {0.5, 0.25, 0.75, 0.125};
    std::vector<std::size_t> out;
    for (std::size_t j = 0; j < per_round; ++j)
      out.push_back(
          std::min(e.groups - 1, static_cast<std::size_t>((j + offsets[r]) * e.groups / per_round)));
    return out;
  };
  std::set<std::size_t> picked;
  using Clock = std::chrono::steady_clock;
  const mock::ScopedThreads one(1);
  double warm_seconds = 0.0;
  {
    const auto t0 = Clock::now();
    detail::run_group_named(plan, *executor, round_groups(0).front());
    warm_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  }
  e.load_seconds = 0.0;
  double sample_seconds = 0.0, sample_tasks = 0.0, entry_bytes = 0.0;
  std::map<std::string, double> row_bytes;  // per table, over the sample
  const std::vector<detail::OutputTable> tables =
      detail::output_tables(plan, executor->slit_columns(), executor->profile_columns());
  for (std::size_t round = 0; round < 4 && (round == 0 || (sample_seconds < options.min_sample_seconds &&
                                                           picked.size() < options.max_sample_groups));
       ++round)
    for (const std::size_t g : round_groups(round)) {
      if (!picked.insert(g).second) continue;
      const auto t0 = Clock::now();
      const GroupRows rows = detail::run_group_named(plan, *executor, g);
      sample_seconds += std::chrono::duration<double>(Clock::now() - t0).count();
      sample_tasks += static_cast<double>(plan.groups[g].size());
      entry_bytes += static_cast<double>(serialize_group(rows).size());
      for (const auto& t : tables)
        for (const auto& r : rows.*t.rows) row_bytes[t.name] += csv_line_bytes(r);
    }
  e.sampled_groups = picked.size();
  e.group_seconds = sample_seconds / static_cast<double>(picked.size());
  // Loading scales with the particles of each source; the warm-up's excess
  // over a group (the load, the truth, first-touch) is paid per source.
  const double once = std::max(0.0, warm_seconds - e.group_seconds);
  for (const double n : counts) e.load_seconds += once * n / counts[0];
  e.sample_peak_bytes = peak_rss_bytes();

  // Disk: each table's header and its rows per task, the journal's entries
  // per group, the maps per task, the intrinsic analyses per source, the
  // small files.
  const double per_task = 1.0 / sample_tasks, tasks = static_cast<double>(e.tasks);
  for (const auto& t : tables)
    e.file_bytes[t.name] = csv_line_bytes(t.columns) + row_bytes[t.name] * per_task * tasks;
  const double mean_entry = entry_bytes / static_cast<double>(picked.size());
  double journal_header = 40.0;
  for (const auto& in : detail::input_identities(plan))
    journal_header += 10.0 + static_cast<double>(in.name.size() + in.fingerprint.size());
  e.file_bytes[".twmock-journal"] = journal_header + mean_entry * static_cast<double>(e.groups);
  e.file_bytes["resolved_config.yaml"] =
      static_cast<double>(detail::resolved_config_text(plan, settings.version, settings.git_hash).size());
  // manifest.json: the resolved config as JSON (indented by two more spaces
  // per line) and ~1.5 kB of run description.
  const std::string json = plan.config.resolved_json();
  e.file_bytes["manifest.json"] =
      1500.0 + static_cast<double>(json.size() + 2 * std::count(json.begin(), json.end(), '\n'));
  e.file_bytes[".twmock-complete"] = 20.0 + 30.0 * static_cast<double>(tables.size() + 2);
  if (plan.config.base.output.maps) {
    double maps = 0.0;  // the sampled tasks' maps (the warm-up's may be one of them)
    for (const std::size_t g : picked)
      for (std::size_t t = plan.groups[g].first; t < plan.groups[g].last; ++t) {
        char name[32];
        std::snprintf(name, sizeof name, "task_%06zu.fits", t);
        std::error_code ec;
        const auto size = fs::file_size(scratch.path / "maps" / name, ec);
        if (!ec) maps += static_cast<double>(size);
      }
    e.file_bytes["maps/"] = maps * per_task * tasks;
  }
  if (const double intrinsic = bytes_under(scratch.path / "intrinsic"); intrinsic > 0.0)
    e.file_bytes["intrinsic/"] = intrinsic * static_cast<double>(sources.size());
  for (const auto& [name, bytes] : e.file_bytes) e.output_bytes += bytes;

  // Memory per rank: the sample's peak (the source, one executor, the plan)
  // plus, per further thread, its fine grids (~128 bytes per pixel: the
  // maps, the integer deposits and the padded FFT arrays) and its jackknife
  // group numbers (1 byte per particle), a second source held while the
  // first is in use, and on rank 0 the rows (journal text in 4 MB blocks)
  // and the CSV writers' 1 MB buffers.
  const int threads = std::min(mock::resolve_threads(options.threads), max_thread_count());
  const bool across =
      threads > 1 && e.groups >= static_cast<std::size_t>(threads) * static_cast<std::size_t>(e.ranks);
  e.threads = across ? threads : 1;
  e.per_thread_bytes = 128.0 * e.fine_grid_pixels + (e.jackknife_groups > 0 ? e.particles : 0.0);
  e.rows_bytes = mean_entry * static_cast<double>(e.groups) + 4.0 * 0x1p20;
  const double second_source = counts.size() > 1 ? 29.0 * counts[1] : 0.0;
  e.peak_memory_bytes = e.sample_peak_bytes + (e.threads - 1) * e.per_thread_bytes + second_source +
                        e.rows_bytes + static_cast<double>(tables.size()) * 0x1p20;

  // Time: the load (every rank loads its own copy, at once), then the groups
  // over the cores, then the outputs (~200 MB/s of CSV formatting and writes).
  const double hw = std::max(1u, std::thread::hardware_concurrency());
  const double cores = across ? std::min<double>(threads, hw) * e.ranks : std::min<double>(threads, hw);
  e.speedup = std::min(speedup(cores, across || e.ranks > 1), static_cast<double>(e.groups));
  e.speedup = std::max(e.speedup, 1.0);
  e.wall_seconds = e.load_seconds + static_cast<double>(e.groups) * e.group_seconds / e.speedup +
                   e.output_bytes / 200e6 + (e.ranks > 1 ? 0.5 : 0.0);
  return e;
}

}  // namespace pipelines
