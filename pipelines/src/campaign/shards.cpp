// Shards of a campaign (`twmock run --shard K/N`) and their merge (`twmock
// merge`): a shard is a run of a contiguous slice of the plan's groups whose
// rows stay in its journal; the merge checks that the shards make up one
// campaign and writes its outputs from their journals, as a single run
// writes them (docs/OUTPUTS.md, "Shards").
#include <unistd.h>

#include <algorithm>
#include <cinttypes>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "pipelines/executor.hpp"
#include "pipelines/tasks.hpp"
#include "run_directory.hpp"
#include "runner_detail.hpp"
#include "twcore/csv_table.hpp"
#include "twcore/error.hpp"

namespace pipelines {
namespace detail {
namespace {

namespace fs = std::filesystem;

const char* const shard_magic = "twmock-shard 1";
// The kind of plan a shard is a slice of (twmock run's campaign of sweeps).
const char* const plan_kind = "campaign";

std::string hex(std::uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016" PRIx64, v);
  return buf;
}

// What .twmock-shard says.
struct ShardInfo {
  fs::path dir;
  std::string config_hash, kind;
  Shard shard;
  std::size_t first = 0, last = 0;
  std::string config_file;  // as the shard's run was given it (manifest.json's config_file)
};

// A file of a shard directory as text, never through a symbolic link.
std::string read_shard_file(const fs::path& path, const std::string& what) {
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(path, ec);
  if (!fs::is_regular_file(st))
    throw twcore::ConfigError(path.string() + ": " + (fs::exists(st) ? "not a regular file" : "missing") +
                              ": " + what);
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

ShardInfo read_shard_info(const fs::path& dir) {
  if (const std::string why = incomplete_reason(dir); !why.empty())
    throw twcore::ConfigError(dir.string() + ": not a finished shard (" + why +
                              "): finish it with the same twmock run --shard command and --resume");
  const fs::path path = shard_path(dir);
  std::istringstream in(read_shard_file(path, "expected the shard of a twmock run --shard K/N"));
  ShardInfo info;
  info.dir = dir;
  std::string magic, key;
  std::getline(in, magic);
  bool ok = magic == shard_magic;
  ok = ok && (in >> key >> info.config_hash) && key == "config_hash";
  ok = ok && (in >> key >> info.shard.k >> info.shard.n) && key == "shard";
  ok = ok && (in >> key >> info.kind) && key == "kind";
  ok = ok && (in >> key >> info.first >> info.last) && key == "groups";
  ok = ok && (in >> key) && key == "config_file" && in.get() == ' ' && std::getline(in, info.config_file);
  if (!ok || info.shard.n == 0 || info.shard.k == 0 || info.shard.k > info.shard.n)
    throw twcore::ConfigError(path.string() + ": damaged: expected twmock's shard description");
  return info;
}

// FFTW wisdom as a sorted list of lines (its export order is not stable).
std::vector<std::string> wisdom_lines(const fs::path& dir) {
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(run_state_path(dir), ec))) return {};
  std::istringstream in(read_shard_file(run_state_path(dir), "expected FFTW wisdom"));
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  std::sort(lines.begin(), lines.end());
  return lines;
}

// Copies `from` to `to` through a temporary beside it, renamed when complete.
void copy_atomically(const fs::path& from, const fs::path& to) {
  const fs::path tmp =
      to.parent_path() / ("." + to.filename().string() + ".tmp-" + std::to_string(::getpid()));
  fs::copy_file(from, tmp, fs::copy_options::overwrite_existing);
  fs::rename(tmp, to);
}

}  // namespace

std::size_t tasks_of(const CampaignPlan& plan, std::size_t first, std::size_t last) {
  std::size_t n = 0;
  for (std::size_t g = first; g < last; ++g) n += plan.groups[g].size();
  return n;
}

std::uint64_t journal_hash(const CampaignPlan& plan, const std::optional<Shard>& shard) {
  return shard ? mix64(plan.config_hash ^ fnv1a64("shard " + shard->text())) : plan.config_hash;
}

fs::path shard_path(const fs::path& dir) { return dir / ".twmock-shard"; }

std::vector<std::string> write_shard(const CampaignPlan& plan, const Shard& shard,
                                     const RunOptions& options) {
  const std::size_t g = plan.groups.size();
  twcore::write_text_atomically(options.out_dir / "resolved_config.yaml",
                                resolved_config_text(plan, options.version, options.git_hash));
  twcore::write_text_atomically(shard_path(options.out_dir),
                                std::string(shard_magic) + "\nconfig_hash " + hex(plan.config_hash) +
                                    "\nshard " + std::to_string(shard.k) + " " + std::to_string(shard.n) +
                                    "\nkind " + plan_kind + "\ngroups " + std::to_string(shard.first(g)) +
                                    " " + std::to_string(shard.last(g)) + "\nconfig_file " +
                                    plan.config.source + "\n");
  return {"resolved_config.yaml", ".twmock-shard"};
}

}  // namespace detail

RunSummary merge_shards(const MergeOptions& options) {
  namespace fs = std::filesystem;
  using detail::ShardInfo;
  if (options.shards.empty()) throw twcore::ConfigError("twmock merge: no shard directories given");
  // One campaign: the same hash, kind and N; each K once; none missing.
  std::vector<ShardInfo> shards;
  for (const fs::path& dir : options.shards) shards.push_back(detail::read_shard_info(dir));
  const ShardInfo& a = shards.front();
  std::map<std::size_t, const ShardInfo*> by_k;
  for (const ShardInfo& s : shards) {
    const std::string which = s.dir.string() + " (shard " + s.shard.text() + ")";
    if (s.config_hash != a.config_hash)
      throw twcore::ConfigError(which + " is a shard of another campaign: config hash " + s.config_hash +
                                ", " + a.dir.string() + "'s is " + a.config_hash);
    if (s.kind != a.kind || s.shard.n != a.shard.n)
      throw twcore::ConfigError(which + " does not split the campaign as " + a.dir.string() + " (shard " +
                                a.shard.text() + ", " + a.kind + ") does");
    if (const auto [it, fresh] = by_k.emplace(s.shard.k, &s); !fresh)
      throw twcore::ConfigError(which + " is given twice: " + it->second->dir.string() + " is shard " +
                                s.shard.text() + " too");
  }
  std::string missing;
  for (std::size_t k = 1; k <= a.shard.n; ++k)
    if (!by_k.count(k)) missing += (missing.empty() ? "" : ", ") + Shard{k, a.shard.n}.text();
  if (!missing.empty())
    throw twcore::ConfigError("twmock merge: shard " + missing + " missing (given " +
                              std::to_string(shards.size()) + " of " + std::to_string(a.shard.n) +
                              ": run twmock run --shard for the rest)");

  // The plan, from the config the shards resolved (the same text in each).
  const fs::path config_file = a.dir / "resolved_config.yaml";
  const std::string config_text =
      detail::read_shard_file(config_file, "expected the shard's resolved config");
  for (const ShardInfo& s : shards)
    if (detail::read_shard_file(s.dir / "resolved_config.yaml", "expected the shard's resolved config") !=
        config_text)
      throw twcore::ConfigError((s.dir / "resolved_config.yaml").string() + " differs from " +
                                config_file.string() +
                                ": the shards were run with other twmock versions or configs");
  CampaignConfig config = load_campaign_config(config_file, {});
  config.source = a.config_file;  // the run's, not the shard's copy
  const CampaignPlan plan = plan_campaign(config);
  if (detail::hex(plan.config_hash) != a.config_hash)
    throw twcore::ConfigError(config_file.string() + ": does not give the shards' config hash " +
                              a.config_hash + " (" + detail::hex(plan.config_hash) +
                              "): written by another twmock version?");
  const std::vector<std::string> wisdom = detail::wisdom_lines(a.dir);
  for (const ShardInfo& s : shards)
    if (detail::wisdom_lines(s.dir) != wisdom)
      throw twcore::ConfigError(
          s.dir.string() + " used other FFT plans than " + a.dir.string() +
          " (.twmock-fft-wisdom): their numbers would differ in the last digits; run every "
          "shard with the same --fft-wisdom, or none");

  // The rows: each shard's journal holds exactly its groups.
  ExecutorSettings settings;
  std::unique_ptr<TaskExecutor> probe = make_pipeline_executor_factory(settings)();
  const std::size_t n_slit = probe->slit_columns().size(), n_profile = probe->profile_columns().size();
  detail::CompletedGroups done(plan.groups.size());
  std::vector<JournalInput> inputs;
  for (const auto& [k, s] : by_k) {
    const std::size_t first = s->shard.first(plan.groups.size()), last = s->shard.last(plan.groups.size());
    if (s->first != first || s->last != last)
      throw twcore::ConfigError(detail::shard_path(s->dir).string() + ": groups " + std::to_string(s->first) +
                                "-" + std::to_string(s->last) + ", not the " + std::to_string(first) + "-" +
                                std::to_string(last) + " of shard " + s->shard.text());
    const auto validate = [&](const GroupRows& rows) -> std::string {
      if (rows.group < first || rows.group >= last)
        return "group " + std::to_string(rows.group) + " of another shard";
      if (done.has(rows.group)) return "group " + std::to_string(rows.group) + " twice";
      return detail::check_recovered(plan, rows, n_slit, n_profile);
    };
    const std::vector<JournalInput> read =
        read_journal(s->dir, detail::journal_hash(plan, s->shard), validate,
                     [&](GroupRows&& rows) { done.add(rows.group, serialize_group(rows)); });
    if (k == by_k.begin()->first) {
      inputs = read;
    } else if (read != inputs) {
      throw twcore::ConfigError(s->dir.string() + " read other snapshots than " +
                                by_k.begin()->second->dir.string() +
                                " (or the same path changed between them; their journals' inputs differ)");
    }
    for (std::size_t g = first; g < last; ++g)
      if (!done.has(g))
        throw twcore::ConfigError(Journal::path_in(s->dir).string() + ": group " + std::to_string(g) +
                                  " is missing: the shard did not finish");
  }

  // The outputs, as run_campaign writes them.
  RunOptions run;
  run.out_dir = options.out_dir;
  run.version = options.version;
  run.git_hash = options.git_hash;
  run.command_line = options.command_line;
  run.fft_plans = wisdom.empty() ? "FFTW_ESTIMATE" : "FFTW_MEASURE";
  detail::OutputContext context;
  context.start_time = detail::utc_now_iso8601();
  context.start = std::chrono::steady_clock::now();
  context.slit_columns = probe->slit_columns();
  context.profile_columns = probe->profile_columns();
  std::error_code ec;
  const bool existed = fs::exists(fs::symlink_status(options.out_dir, ec));
  detail::RunDirectory dir(options.out_dir, false, plan.config.base.output.maps);
  RunSummary summary;
  summary.n_tasks = plan.tasks.size();
  try {
    Journal journal(options.out_dir, plan.config_hash, false, inputs);
    dir.begin();
    for (std::size_t g = 0; g < done.size(); ++g) {
      std::string entry = serialize_group(done.rows(g));
      journal.append(entry);
    }
    if (!wisdom.empty())
      detail::copy_atomically(detail::run_state_path(a.dir), detail::run_state_path(options.out_dir));
    // Maps of each shard's tasks, and the intrinsic analyses (one directory
    // per source, the same in every shard that computed it).
    for (const auto& [k, s] : by_k) {
      // Only the shard's own tasks: its directory may hold an older run's maps.
      if (plan.config.base.output.maps)
        for (std::size_t g = s->first; g < s->last; ++g)
          for (std::size_t t = plan.groups[g].first; t < plan.groups[g].last; ++t) {
            char name[32];
            std::snprintf(name, sizeof name, "task_%06zu.fits", t);
            detail::copy_atomically(s->dir / "maps" / name, options.out_dir / "maps" / name);
          }
      const fs::path intrinsic = s->dir / "intrinsic";
      if (fs::is_directory(fs::symlink_status(intrinsic, ec)))
        fs::copy(intrinsic, options.out_dir / "intrinsic",
                 fs::copy_options::recursive | fs::copy_options::skip_existing);
    }
    dir.commit(detail::write_outputs(plan, done, run, context, summary));
  } catch (...) {
    // Nothing half-merged is left: the directory goes if the merge made it
    // (with the maps it copied), else what abandon() removes.
    dir.abandon(0, plan.tasks.size());
    if (!existed) fs::remove_all(options.out_dir, ec);
    throw;
  }
  return summary;
}

}  // namespace pipelines
