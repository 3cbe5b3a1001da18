// What the serial and the MPI runner do alike around the groups: open the
// output directory and the journal, check what a journal gives back, name a
// failing group by its task.
#include <cstdio>

#include "run_directory.hpp"
#include "runner_detail.hpp"
#include "twcore/error.hpp"
#include "twcore/radial_tw.hpp"

namespace pipelines::detail {

std::string check_recovered(const CampaignPlan& plan, const GroupRows& rows, std::size_t n_slit_columns,
                            std::size_t n_profile_columns) {
  if (rows.group >= plan.groups.size())
    return "group " + std::to_string(rows.group) + " of a plan of " + std::to_string(plan.groups.size());
  const TaskGroup& g = plan.groups[rows.group];
  const std::size_t n_params = task_parameter_columns(plan).size();
  // Every row has its table's columns and names a task of this group.
  const auto rows_ok = [&](const std::vector<std::vector<std::string>>& table, std::size_t n_cells) {
    for (const auto& r : table) {
      if (r.size() != n_cells) return false;
      std::size_t id = 0;
      try {
        id = std::stoul(r[0]);
      } catch (const std::exception&) {
        return false;
      }
      if (id < g.first || id >= g.last || r[0] != std::to_string(id)) return false;
    }
    return true;
  };
  if (!rows_ok(rows.results, result_columns(plan).size())) return "a result row of the wrong shape or task";
  // Every task of the group has result rows, in task order.
  std::size_t expect = g.first;
  for (const auto& r : rows.results) {
    if (r[0] == std::to_string(expect + 1) && expect + 1 < g.last) ++expect;
    if (r[0] != std::to_string(expect)) return "result rows out of task order";
  }
  if (rows.results.empty() || expect + 1 != g.last) return "result rows missing for some task";
  if (!rows_ok(rows.slits, n_params + n_slit_columns)) return "a slit row of the wrong shape or task";
  if (!rows_ok(rows.profiles, n_params + n_profile_columns))
    return "a profile row of the wrong shape or task";
  if (!rows_ok(rows.pa_scan, n_params + pa_scan_columns().size()))
    return "a pa_scan row of the wrong shape or task";
  if (!rows_ok(rows.radial_tw, n_params + twcore::radial_tw_columns().size()))
    return "a radial_tw row of the wrong shape or task";
  return {};
}

void rethrow_annotated(const std::string& before, const std::string& after) {
  try {
    throw;
  } catch (const twcore::InputError& e) {
    throw twcore::InputError(before + e.what() + after);
  } catch (const twcore::ConfigError& e) {
    throw twcore::ConfigError(before + e.what() + after);
  } catch (const twcore::NumericalError& e) {
    throw twcore::NumericalError(before + e.what() + after);
  } catch (const twcore::Error& e) {
    throw twcore::Error(before + e.what() + after);
  }
}

std::string prepare_run_state(const CampaignPlan& plan, TaskExecutor& probe, const RunOptions& options) {
  const std::string stored = stored_run_state(options);
  try {
    return probe.prepare(plan, stored);
  } catch (const twcore::Error&) {
    if (stored.empty()) throw;
    rethrow_annotated("", " (with the FFTW wisdom of " + stored_run_state_file(options).string() + ")");
  }
}

void check_inputs(const CampaignPlan& plan, TaskExecutor& executor) {
  try {
    executor.check(plan);
  } catch (const twcore::Error& e) {
    if (std::string(e.what()).rfind(plan.config.source, 0) == 0) throw;
    rethrow_annotated(plan.config.source + ": ", "");
  }
}

GroupRows run_group_named(const CampaignPlan& plan, TaskExecutor& executor, std::size_t group) {
  try {
    return run_group_rows(plan, executor, group);
  } catch (const twcore::Error&) {
    const Task& t = plan.tasks[plan.groups[group].first];
    std::string label;
    for (std::size_t a = 0; a < plan.config.axes.size(); ++a)
      label += (label.empty() ? "" : ", ") + plan.config.axes[a].path + "=" + plan.axis_label(t, a);
    rethrow_annotated(
        plan.config.source + " (task " + std::to_string(t.id) + (label.empty() ? "" : ": " + label) + "): ",
        "");
  }
}

OpenRun::OpenRun() = default;
OpenRun::OpenRun(OpenRun&&) noexcept = default;
OpenRun& OpenRun::operator=(OpenRun&&) noexcept = default;
OpenRun::~OpenRun() = default;

OpenRun open_run(const CampaignPlan& plan, const RunOptions& options, const TaskExecutor& probe) {
  OpenRun run;
  run.dir = std::make_unique<RunDirectory>(options.out_dir, options.resume, plan.config.base.output.maps);
  const std::size_t n_slit = probe.slit_columns().size(), n_profile = probe.profile_columns().size();
  run.journal = std::make_unique<Journal>(
      options.out_dir, journal_hash(plan, options.shard), options.resume, input_identities(plan),
      [&](const GroupRows& rows) { return check_recovered(plan, rows, n_slit, n_profile); });
  // Even with --quiet: rows are being recomputed because stored ones were damaged.
  if (!run.journal->damaged().empty())
    std::fprintf(stderr, "twmock: warning: %s\n", run.journal->damaged().c_str());
  run.dir->begin();
  run.done = CompletedGroups(plan.groups.size());
  for (const auto& r : run.journal->recovered()) run.done.add(r.group, serialize_group(r));
  return run;
}

}  // namespace pipelines::detail
