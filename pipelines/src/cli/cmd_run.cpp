// twmock run CONFIG: the campaign of a config's sweeps (docs/CONFIG.md), its
// outputs in --out DIR (docs/OUTPUTS.md), and a short summary table of the
// recovered vs true pattern speeds.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "campaign/runner_detail.hpp"
#include "cli/commands.hpp"
#include "cli/result_table.hpp"
#include "cli/interrupt.hpp"
#include "cli/plan_print.hpp"
#include "cli/report_page.hpp"
#include "pipelines/campaign.hpp"
#include "pipelines/config_loader.hpp"
#include "pipelines/executor.hpp"
#include "campaign/mpi_session.hpp"
#include "pipelines/tasks.hpp"
#include "twcore/error.hpp"
#include "twmock_version.hpp"

namespace pipelines::cli {
namespace {

struct RunArgs {
  std::string config;
  std::string out;
  std::vector<std::string> snapshots;
  std::vector<std::string> sets;
  bool resume = false;
  bool quiet = false;
  bool report = false;
  int threads = 0;
  double progress_interval_s = 5.0;
  std::string fft_wisdom;
  bool fft_measure = false;
  bool fft_estimate = false;
  bool dry_run = false;
  bool json = false;
  std::string max_memory;  // --max-memory SIZE ("" = run.max_memory)
  std::string shard;       // --shard K/N
  std::string command_line;
};

// "K/N" with 1 <= K <= N.
std::optional<Shard> parse_shard(const std::string& text) {
  if (text.empty()) return std::nullopt;
  Shard s;
  char slash = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%zu%c%zu%c", &s.k, &slash, &s.n, &extra) != 3 || slash != '/' || s.k < 1 ||
      s.k > s.n || s.n > 1000000 || text.find_first_not_of("0123456789/") != std::string::npos)
    throw twcore::ConfigError("--shard " + text + ": expected K/N with 1 <= K <= N <= 1000000 (e.g. --shard 2/8)");
  return s;
}

// One CSV line -> cells (RFC 4180 quoting).
std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> cells(1);
  bool quoted = false;
  for (std::size_t k = 0; k < line.size(); ++k) {
    const char c = line[k];
    if (quoted) {
      if (c == '"' && k + 1 < line.size() && line[k + 1] == '"') {
        cells.back() += '"';
        ++k;
      } else if (c == '"') {
        quoted = false;
      } else {
        cells.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      cells.emplace_back();
    } else {
      cells.back() += c;
    }
  }
  return cells;
}

// The summary table: a few columns of results.csv, at most 40 rows
// (print_result_table: Omega_p +- omega_err, and a flagged row's reason).
void print_summary(const std::filesystem::path& dir) {
  // results.csv, or results.ecsv (output.table_format: ecsv) below its '#' header.
  std::error_code ec;
  const bool ecsv = !std::filesystem::exists(dir / "results.csv", ec);
  const std::filesystem::path results = dir / (ecsv ? "results.ecsv" : "results.csv");
  std::ifstream in(results);
  std::string line;
  while (std::getline(in, line) && ecsv && line.rfind('#', 0) == 0) {
  }
  if (line.empty()) return;
  const std::vector<std::string> header = split_csv(line);
  auto column = [&](const char* name) {
    for (std::size_t k = 0; k < header.size(); ++k)
      if (header[k] == name) return static_cast<int>(k);
    return -1;
  };
  const std::vector<std::string> labels = {"phi_bar", "incl", "seeing_fwhm", "slit_width"};
  std::vector<int> label_index;
  for (const auto& l : labels) label_index.push_back(column(l.c_str()));
  const int method = column("method"), omega = column("omega_p"), err = column("omega_err"),
            err_method = column("omega_err_method"), truth = column("omega_true"), rel = column("rel_error"),
            status = column("status"), reason = column("reason"), bar = column("bar_half_length_kpc"),
            bar_source = column("bar_half_length_source");
  std::set<std::pair<std::string, std::string>> bars;  // the inner slits' bar lengths, and whence
  std::vector<PrintedRow> rows;
  std::size_t total = 0;
  const std::size_t max_rows = 40;
  while (std::getline(in, line)) {
    ++total;
    const std::vector<std::string> c = split_csv(line);
    auto get = [&](int k) { return k >= 0 && k < static_cast<int>(c.size()) ? c[k] : std::string(); };
    if (bars.size() < 8) bars.emplace(get(bar), get(bar_source));
    if (rows.size() >= max_rows) continue;
    auto number = [&](int k) -> std::optional<double> {
      const std::string v = get(k);
      return v.empty() ? std::nullopt : std::optional<double>(std::stod(v));
    };
    PrintedRow r;
    for (const int k : label_index) r.labels.push_back(get(k));
    r.method = get(method);
    r.omega_p = number(omega);
    r.omega_err = number(err);
    r.omega_err_method = get(err_method);
    r.omega_true = number(truth);
    r.rel_error = number(rel);
    r.status = get(status);
    r.reason = get(reason);
    rows.push_back(std::move(r));
  }
  print_result_table(stdout, {"phi_bar", "incl", "seeing", "slit"}, rows, true, max_rows, total,
                     results.string());
  for (const auto& [kpc, source] : bars)
    if (!source.empty())
      std::printf("inner slits: bar half-length %.3g kpc (%s)\n", std::strtod(kpc.c_str(), nullptr),
                  source.c_str());
}

// FFTW_ESTIMATE plans unless asked otherwise: they do not depend on timing,
// so separate runs give the same bytes (docs/OUTPUTS.md). A --resume keeps
// the interrupted run's kind (a measured run stored its wisdom in DIR): one
// run's groups must not mix two roundings.
bool measure_fft(const RunArgs& args, const std::filesystem::path& out_dir) {
  const bool asked = args.fft_measure || !args.fft_wisdom.empty();
  std::error_code ec;
  // (A --resume without a directory is refused by the runner, naming it.)
  if (!args.resume || !std::filesystem::is_directory(out_dir, ec)) return asked;
  const std::filesystem::path wisdom = detail::run_state_path(out_dir);
  const bool measured = std::filesystem::exists(std::filesystem::symlink_status(wisdom, ec));
  if (measured && args.fft_estimate)
    throw twcore::ConfigError(wisdom.string() +
                              ": the interrupted run used FFTW_MEASURE plans (this wisdom): "
                              "--resume continues with them; drop --fft-estimate");
  if (!measured && asked)
    throw twcore::ConfigError(out_dir.string() +
                              ": the interrupted run used FFTW_ESTIMATE plans (no "
                              ".twmock-fft-wisdom): --resume continues with them; drop --fft-measure and "
                              "--fft-wisdom");
  return measured;
}

void run(const RunArgs& args) {
  // Before any thread exists (MPI's, OpenMP's), so that all inherit the mask.
  handle_interrupts();
  // MPI only when launched by mpirun; must come before anything else so that
  // every rank sees the same config errors.
  MpiSession mpi;
  const MpiWorld world = mpi_world();
  ConfigOverrides overrides;
  overrides.snapshots = args.snapshots;
  overrides.sets = args.sets;
  const CampaignConfig config = load_campaign_config(std::filesystem::path(args.config), overrides);
  const CampaignPlan plan = plan_campaign(config);
  const std::optional<Shard> shard = parse_shard(args.shard);
  const std::optional<double> max_memory =
      args.max_memory.empty() ? config.base.run.max_memory_bytes
                              : std::optional<double>(parse_size(args.max_memory, "--max-memory"));
  if (args.dry_run || max_memory) {
    // The estimate of twmock plan, before the output directory is touched.
    if (args.dry_run && world.rank != 0) return;
    ExecutorSettings es;
    es.version = TWMOCK_VERSION;
    es.git_hash = TWMOCK_GIT_HASH;
    const CampaignEstimate e = estimate_campaign(plan, es, {world.size, args.threads});
    if (args.dry_run) {
      print_estimate(stdout, args.config, e, args.json);
      return;
    }
    const double peak = mpi_max(e.peak_memory_bytes);  // every rank takes the same decision
    if (peak > *max_memory)
      throw twcore::ConfigError(
          config.source + ": the estimated peak memory per rank is " + megabytes(peak) + " (twmock plan " +
          args.config + " shows it), more than " +
          (args.max_memory.empty() ? "run.max_memory" : "--max-memory") + " = " + megabytes(*max_memory) +
          ": raise the limit, run fewer threads per rank (--threads), or fewer particles");
  }

  RunOptions options;
  options.out_dir = args.out.empty() ? config.base.output.dir : args.out;
  options.resume = args.resume;
  options.quiet = args.quiet || world.rank != 0;
  options.threads = args.threads;
  options.progress_interval_s = args.progress_interval_s;
  options.fft_wisdom_file = args.fft_wisdom;
  options.version = TWMOCK_VERSION;
  options.git_hash = TWMOCK_GIT_HASH;
  options.command_line = args.command_line;
  options.shard = shard;
  if (world.rank == 0) set_interrupt_directory(options.out_dir);
  ExecutorSettings settings;
  settings.out_dir = options.out_dir;
  settings.measure_fft = measure_fft(args, options.out_dir);
  options.fft_plans = settings.measure_fft ? "FFTW_MEASURE" : "FFTW_ESTIMATE";
  settings.version = TWMOCK_VERSION;
  settings.git_hash = TWMOCK_GIT_HASH;
  const RunSummary summary = run_campaign(plan, make_pipeline_executor_factory(settings), options);
  if (world.rank != 0) return;
  if (shard) {
    if (!args.quiet)
      std::printf("twmock run: shard %s, %zu tasks (%zu resumed) in %.1f s -> %s (twmock merge OUT and the %zu shard "
                  "directories, when all are done)\n",
                  shard->text().c_str(), summary.n_tasks, summary.n_recovered, summary.wall_seconds,
                  options.out_dir.c_str(), shard->n);
    return;
  }
  if (!args.quiet) {
    std::printf("twmock run: %zu tasks (%zu resumed) in %.1f s -> %s\n", summary.n_tasks, summary.n_recovered,
                summary.wall_seconds, options.out_dir.c_str());
    print_summary(options.out_dir);
  }
  if (args.report)  // the page of the finished run (twmock report); its path on the last line
    if (const int rc = write_report(options.out_dir, "", "", args.quiet); rc != 0) throw ExitStatus{rc};
}

}  // namespace

void add_run_command(CLI::App& app) {
  auto args = std::make_shared<RunArgs>();
  auto* cmd = app.add_subcommand(
      "run",
      "Run a campaign: every combination of the config's sweeps, mock-observed and measured with the TW "
      "method. Writes results.csv, slits.csv, manifest.json and resolved_config.yaml in --out DIR.");
  cmd->add_option("config", args->config, "YAML config (docs/CONFIG.md)")->required();
  cmd->add_option("--out", args->out, "output directory (default: output.dir of the config)");
  cmd->add_option("--snapshot", args->snapshots,
                  "snapshot file (repeatable: several snapshots are a sweep axis); overrides snapshot.path");
  cmd->add_option("--set", args->sets,
                  "override a key, the value parsed as YAML: --set view.incl=60, "
                  "--set 'view.incl={from: 15, to: 75, step: 15}', --set 'tw.methods=[tw_average]'");
  cmd->add_flag("--resume", args->resume, "continue an interrupted run in --out DIR (same config)");
  cmd->add_flag("--quiet", args->quiet, "no progress line and no summary");
  auto* report = cmd->add_flag("--report", args->report, "write DIR/report.html at the end, as twmock report DIR does");
  auto* dry_run = cmd->add_flag("--dry-run", args->dry_run,
                                "print what twmock plan prints (tasks, memory, disk, time) and exit, writing nothing");
  cmd->add_flag("--json", args->json, "with --dry-run: one JSON object, as twmock plan --json")->needs(dry_run);
  cmd->add_option("--max-memory", args->max_memory,
                  "refuse to start, before any work, when the estimated peak memory per rank (twmock plan) exceeds "
                  "SIZE (16G, 512MiB, 2.5GB; overrides run.max_memory)");
  cmd->add_option("--shard", args->shard,
                  "run only the K-th of N slices of the tasks (K/N, e.g. 2/8) into --out: a shard for twmock merge")
      ->excludes(report);
  cmd->add_option("--progress-interval", args->progress_interval_s,
                  "seconds between progress lines when stderr is not a terminal (a log)")
      ->capture_default_str()
      ->check(CLI::Validator(
          [](const std::string& text) -> std::string {
            // NaN passes a range check (every comparison is false): say what is expected.
            double v = 0.0;
            if (!CLI::detail::lexical_cast(text, v) || !(v >= 0.0 && v <= 86400.0))
              return "'" + text + "': expected seconds in [0, 86400]";
            return {};
          },
          "SECONDS"));
  auto* measure = cmd->add_flag("--fft-measure", args->fft_measure,
                                "FFTW_MEASURE plans: faster transforms, chosen by timing, so separate runs "
                                "differ in the last digits unless they share --fft-wisdom");
  auto* wisdom =
      cmd->add_option("--fft-wisdom", args->fft_wisdom,
                      "FFTW wisdom file shared between --fft-measure runs (implies it): read if it "
                      "exists, written after planning; runs sharing it give byte-identical outputs");
  cmd->add_flag("--fft-estimate", args->fft_estimate,
                "FFTW_ESTIMATE plans (the default): the same in every run, so the same inputs give the same "
                "bytes")
      ->excludes(measure)
      ->excludes(wisdom);
  cmd->add_option("--threads", args->threads,
                  "OpenMP threads: 0 (the default) = OMP_NUM_THREADS or all cores, N = at most N (at most 4 "
                  "per hardware thread); no number depends on it")
      ->check(CLI::Validator(
          [](const std::string& text) -> std::string {
            long long v = -1;
            if (!CLI::detail::lexical_cast(text, v) || v < 0 || v > max_thread_count())
              return "'" + text + "': expected 0 (all cores) to " + std::to_string(max_thread_count()) +
                     " (4 per hardware thread of this machine)";
            return {};
          },
          "N"));
  cmd->callback([args] {
    args->command_line = "twmock run " + args->config;
    for (const auto& s : args->snapshots) args->command_line += " --snapshot " + s;
    for (const auto& s : args->sets) args->command_line += " --set '" + s + "'";
    if (!args->out.empty()) args->command_line += " --out " + args->out;
    if (args->resume) args->command_line += " --resume";
    if (args->report) args->command_line += " --report";
    if (args->fft_measure) args->command_line += " --fft-measure";
    if (!args->fft_wisdom.empty()) args->command_line += " --fft-wisdom " + args->fft_wisdom;
    if (args->fft_estimate) args->command_line += " --fft-estimate";
    if (!args->shard.empty()) args->command_line += " --shard " + args->shard;
    if (!args->max_memory.empty()) args->command_line += " --max-memory " + args->max_memory;
    run(*args);
  });
}

}  // namespace pipelines::cli
