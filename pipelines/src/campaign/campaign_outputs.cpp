// Rows and files of a campaign (docs/OUTPUTS.md): results.csv, slits.csv,
// profiles.csv, pa_scan.csv, radial_tw.csv (or .ecsv: output.table_format),
// resolved_config.yaml and manifest.json.
#include <sys/utsname.h>

#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <sstream>
#include <thread>

#include "pipelines/config_value.hpp"
#include "pipelines/output_columns.hpp"
#include "runner_detail.hpp"
#include "twcore/csv_table.hpp"
#include "twcore/error.hpp"
#include "twcore/radial_tw.hpp"
#include "twcore/tw_tables.hpp"

namespace pipelines {
namespace {

// Swept keys already reported by a standard column.
const std::vector<std::pair<std::string, std::string>> standard_keys = {
    {"snapshot.path", "snapshot"},
    {"view.phi_bar", "phi_bar"},
    {"view.incl", "incl"},
    {"view.pa_disk", "pa_disk"},
    {"view.dpa", "dpa"},
    {"observation.psf.fwhm_arcsec", "seeing_fwhm"},
    {"tw.slit_width_arcsec", "slit_width"},
    {"observation.binning.target_sn", "target_sn"},
    {"observation.recast", "recast"},
    {"tw.footprint", "footprint"},
    {"tw.methods", "method"}};

bool is_standard(const std::string& path) {
  for (const auto& [key, column] : standard_keys)
    if (key == path) return true;
  return false;
}

std::string cell(const std::optional<double>& v) {
  return v && std::isfinite(*v) ? twcore::format_number(*v) : std::string();
}

// The task's parameter cells: task id, extra swept keys, then the standard ones.
std::vector<std::string> parameter_cells(const CampaignPlan& plan, const Task& t) {
  std::vector<std::string> cells = {std::to_string(t.id)};
  for (std::size_t a = 0; a < plan.config.axes.size(); ++a)
    if (!is_standard(plan.config.axes[a].path)) cells.push_back(plan.axis_label(t, a));
  const RunConfig& c = t.config;
  cells.push_back(c.uses_model() ? "model" : c.snapshot.path);
  // Without a PSF the seeing is 0, whatever psf.fwhm_arcsec says.
  const double seeing = c.observation.psf.type == mock::PsfType::none ? 0.0 : c.observation.psf.fwhm_arcsec;
  for (const double v : {c.view.phi_bar_deg, c.view.incl_deg, c.view.pa_disk_deg, c.view.dpa_deg, seeing,
                         c.tw.slit_width_arcsec, c.observation.binning.target_sn})
    cells.push_back(config_text(v));
  return cells;
}

// Where the truth of the rows comes from (manifest.json "truth"; the values
// are in results.csv, the intrinsic analyses in intrinsic/<source>/).
std::string truth_json(const RunConfig& c) {
  const SnapshotSection& s = c.snapshot;
  std::string omega = c.uses_model() ? "model (omega_bar_kms_kpc)" : (s.omega_true ? "config" : "none");
  if (s.omega_true_intrinsic)
    omega = s.series.empty() ? "intrinsic: the snapshot's velocities (Dehnen, Semczuk & Schoenrich 2023)"
                             : "intrinsic: the bar angle of snapshot.series against time";
  std::string bar = c.bar_length_intrinsic.empty() ? "config" : "intrinsic:" + c.bar_length_intrinsic;
  if (c.bar_length_auto)
    bar = c.uses_model() ? "auto: model (model.bar_half_length_kpc)"
                         : "auto: intrinsic:consensus (data-driven where none is found)";
  const std::string re =
      s.re_intrinsic ? "intrinsic: projected half-mass radius" : (s.re_kpc ? "config" : "none");
  std::string eps = c.bar_ellipticity_intrinsic ? "intrinsic: first ellipticity maximum" : "config";
  if (c.bar_ellipticity_auto)
    eps = c.uses_model() ? "auto: the paper's epsilon"
                         : "auto: first ellipticity maximum (the paper's epsilon where none is found)";
  return "{\"omega_true\": " + json_quote(omega) + ", \"bar_half_length_kpc\": " + json_quote(bar) +
         ", \"bar_ellipticity\": " + json_quote(eps) + ", \"re_kpc\": " + json_quote(re) + "}";
}

// An earlier run into DIR in the other table format left its tables: the
// new set replaces them, so that no stale table sits beside it.
void remove_other_format_tables(const std::filesystem::path& dir, const std::vector<std::string>& written,
                                twcore::TableFormat format) {
  const twcore::TableFormat other =
      format == twcore::TableFormat::csv ? twcore::TableFormat::ecsv : twcore::TableFormat::csv;
  for (const auto& name : written) {
    const std::string stem = name.substr(0, name.rfind('.'));
    std::error_code ec;
    std::filesystem::remove(dir / twcore::table_file_name(stem, other), ec);
  }
}

}  // namespace

std::vector<std::string> task_parameter_columns(const CampaignPlan& plan) {
  std::vector<std::string> cols = {"task"};
  for (const auto& a : plan.config.axes)
    if (!is_standard(a.path)) cols.push_back(a.path);
  for (const char* c :
       {"snapshot", "phi_bar", "incl", "pa_disk", "dpa", "seeing_fwhm", "slit_width", "target_sn"})
    cols.emplace_back(c);
  return cols;
}

const std::vector<std::string>& pa_scan_columns() { return twcore::pa_scan_columns(); }

const std::vector<std::string>& convergence_profile_columns() {
  static const std::vector<std::string> cols = {"pair",      "side",      "offset_arcsec", "profile_half_length_kpc",
                                                "num",       "den",       "profile_omega_p"};
  return cols;
}

namespace {
// A ProfileRow's cells, in the order of convergence_profile_columns().
std::vector<std::string> profile_cells(const ProfileRow& p) {
  return {std::to_string(p.slit.pair), std::to_string(p.slit.side), cell(p.slit.offset_arcsec),
          cell(p.point.half_length_kpc), cell(p.point.num), cell(p.point.den), cell(p.point.omega_p)};
}
}  // namespace

static bool writes_radial_tw(const CampaignPlan& plan) {
  for (const auto& t : plan.tasks)
    for (const auto m : t.config.tw.methods)
      if (m == twcore::TwMethod::twr) return true;
  return false;
}

static bool writes_pa_scan(const CampaignPlan& plan) {
  for (const auto& t : plan.tasks)
    if (t.config.pa_scan.enabled) return true;
  return false;
}

std::vector<std::string> result_columns(const CampaignPlan& plan) {
  std::vector<std::string> cols = task_parameter_columns(plan);
  for (const char* c : {"n_bins", "recast", "footprint", "method", "n_slits", "n_pairs", "omega_p", "omega_err",
                        "omega_err_method", "omega_err_noise", "omega_p_thin_disk", "omega_true",
                        "omega_true_source", "rel_error", "xc", "vsys", "xc_vsys_mode", "converge_dist_kpc",
                        "converge_dist_re", "bar_half_length_kpc", "bar_half_length_source", "status", "reason", "notes", "reason_codes",
                        "note_codes"})
    cols.emplace_back(c);
  return cols;
}

namespace detail {

GroupRows run_group_rows(const CampaignPlan& plan, TaskExecutor& executor, std::size_t group) {
  GroupRows rows;
  rows.group = group;
  const TaskGroup& g = plan.groups.at(group);
  const std::vector<TaskResult> results = executor.run_group(plan, g, rows.stage_seconds);
  twcore::require(results.size() == g.size(), "internal: executor returned a wrong number of task results");
  for (std::size_t k = 0; k < results.size(); ++k) {
    const Task& t = plan.tasks[g.first + k];
    const TaskResult& r = results[k];
    const std::vector<std::string> params = parameter_cells(plan, t);
    // The truth: the executor's (intrinsic) when it measured one, else the task's.
    const bool intrinsic = !r.truth.omega_true_source.empty();
    const std::optional<double> omega_true = intrinsic ? r.truth.omega_true : t.omega_true;
    const std::string truth_source =
        intrinsic ? r.truth.omega_true_source : (t.config.uses_model() ? "model" : (t.omega_true ? "config" : ""));
    const std::optional<double> re = r.truth.re_kpc ? r.truth.re_kpc : t.config.snapshot.re_kpc;
    for (const MethodResult& mr : r.methods) {
      const twcore::MethodResult& m = mr.tw;
      std::vector<std::string> row = params;
      twcore::TwStatus status = m.status;
      twcore::Reasons reason = m.reason;
      std::optional<double> omega = m.omega_p;
      if (omega && !std::isfinite(*omega)) {
        omega.reset();
        status = twcore::TwStatus::undefined;
        reason.add(twcore::Reason::non_finite, "non-finite omega_p");
      }
      std::optional<double> rel;
      if (omega && omega_true && *omega_true != 0.0) rel = (*omega - *omega_true) / *omega_true;
      std::optional<double> converge_re;
      if (mr.converge_dist_kpc && re && *re > 0.0) converge_re = *mr.converge_dist_kpc / *re;
      row.push_back(r.n_bins ? std::to_string(*r.n_bins) : "");
      row.push_back(t.config.observation.recast ? "true" : "false");
      row.push_back(twcore::to_string(t.config.tw.footprint));
      row.push_back(m.name);
      row.push_back(std::to_string(m.n_slits));
      row.push_back(std::to_string(m.n_pairs));
      row.push_back(cell(omega));
      row.push_back(omega ? cell(m.omega_err) : "");
      row.push_back(omega && m.omega_err ? m.omega_err_method : "");
      row.push_back(omega ? cell(m.omega_err_noise) : "");
      row.push_back(cell(m.omega_p_thin_disk));
      row.push_back(cell(omega_true));
      row.push_back(truth_source);
      row.push_back(cell(rel));
      row.push_back(cell(mr.xc_kpc));
      row.push_back(cell(mr.vsys_kms));
      row.push_back(mr.xc_vsys_mode ? twcore::to_string(*mr.xc_vsys_mode) : "");
      row.push_back(cell(mr.converge_dist_kpc));
      row.push_back(cell(converge_re));
      row.push_back(cell(r.truth.bar_half_length_kpc));
      row.push_back(r.truth.bar_half_length_source);
      row.push_back(twcore::to_string(status));
      row.push_back(reason.text());
      row.push_back(m.notes.text());
      row.push_back(reason.codes());
      row.push_back(m.notes.codes());
      rows.results.push_back(std::move(row));
    }
    for (const auto& s : r.slit_rows) {
      std::vector<std::string> row = params;
      row.insert(row.end(), s.begin(), s.end());
      rows.slits.push_back(std::move(row));
    }
    for (const ProfileRow& p : r.profile_rows) {
      std::vector<std::string> row = params;
      const std::vector<std::string> cells = profile_cells(p);
      row.insert(row.end(), cells.begin(), cells.end());
      rows.profiles.push_back(std::move(row));
    }
    for (const auto& p : r.pa_rows) {
      std::vector<std::string> row = params;
      row.insert(row.end(), p.begin(), p.end());
      rows.pa_scan.push_back(std::move(row));
    }
    for (const auto& w : r.radial_rows) {
      std::vector<std::string> row = params;
      row.insert(row.end(), w.begin(), w.end());
      rows.radial_tw.push_back(std::move(row));
    }
  }
  return rows;
}

std::filesystem::path run_state_path(const std::filesystem::path& out_dir) {
  return out_dir / ".twmock-fft-wisdom";
}

namespace {
// FFTW wisdom is a few kB of text: a FIFO or a device here would hang or
// fill memory, so only a regular file of at most 64 MB is read.
std::string read_text(const std::filesystem::path& path) {
  std::error_code ec;
  const auto st = std::filesystem::status(path, ec);
  const auto size = std::filesystem::is_regular_file(st) ? std::filesystem::file_size(path, ec) : 0;
  if (!std::filesystem::is_regular_file(st) || ec || size > (std::uintmax_t{64} << 20))
    throw twcore::InputError(path.string() + ": not an FFTW wisdom file (expected a regular text file of at most 64 MB)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw twcore::InputError(path.string() + ": cannot read the FFTW wisdom file");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
}  // namespace

std::filesystem::path stored_run_state_file(const RunOptions& options) {
  const std::filesystem::path own = run_state_path(options.out_dir);
  std::error_code ec;
  if (options.resume && std::filesystem::exists(std::filesystem::symlink_status(own, ec))) return own;
  if (!options.fft_wisdom_file.empty() && std::filesystem::exists(options.fft_wisdom_file, ec))
    return options.fft_wisdom_file;
  return {};
}

std::string stored_run_state(const RunOptions& options) {
  const std::filesystem::path file = stored_run_state_file(options);
  return file.empty() ? std::string() : read_text(file);
}

void store_run_state(const RunOptions& options, const std::string& state) {
  if (state.empty()) {
    // An earlier run's wisdom would make a --resume of this one measure.
    std::error_code ec;
    if (!options.resume) std::filesystem::remove(run_state_path(options.out_dir), ec);
    return;
  }
  twcore::write_text_atomically(run_state_path(options.out_dir), state);
  if (!options.fft_wisdom_file.empty()) twcore::write_text_atomically(options.fft_wisdom_file, state);
}

std::string utc_now_iso8601() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string machine_text() {
  utsname u{};
  const std::string threads = std::to_string(std::thread::hardware_concurrency()) + " hardware threads";
  if (::uname(&u) != 0) return threads;
  return std::string(u.nodename) + " (" + u.sysname + " " + u.release + " " + u.machine + ", " + threads +
         ")";
}

std::size_t tasks_in(const CampaignPlan& plan, const CompletedGroups& done) {
  std::size_t n = 0;
  for (std::size_t g = 0; g < done.size(); ++g)
    if (done.has(g)) n += plan.groups[g].size();
  return n;
}

void complete_group(const GroupRows& rows, Journal& journal, CompletedGroups& done) {
  const std::string entry = serialize_group(rows);
  journal.append(entry);
  done.add(rows.group, entry);
}

std::vector<OutputTable> output_tables(const CampaignPlan& plan, const std::vector<std::string>& slit_columns,
                                       const std::vector<std::string>& profile_columns) {
  auto with_parameters = [&](const std::vector<std::string>& columns) {
    std::vector<std::string> cols = task_parameter_columns(plan);
    cols.insert(cols.end(), columns.begin(), columns.end());
    return cols;
  };
  const twcore::TableFormat format = plan.config.base.output.table_format;
  std::vector<OutputTable> tables;
  auto add = [&](const char* stem, std::vector<std::string> columns,
                 std::vector<std::vector<std::string>> GroupRows::*rows) {
    tables.push_back({twcore::table_file_name(stem, format), stem, std::move(columns), rows});
  };
  add("results", result_columns(plan), &GroupRows::results);
  add("slits", with_parameters(slit_columns), &GroupRows::slits);
  if (plan.config.base.output.profiles)
    add("profiles", with_parameters(profile_columns), &GroupRows::profiles);
  if (writes_pa_scan(plan)) add("pa_scan", with_parameters(pa_scan_columns()), &GroupRows::pa_scan);
  if (writes_radial_tw(plan))
    add("radial_tw", with_parameters(twcore::radial_tw_columns()), &GroupRows::radial_tw);
  return tables;
}

std::string resolved_config_text(const CampaignPlan& plan, const std::string& version, const std::string& git_hash) {
  return "# twmock " + version + " (git " + git_hash + "): the resolved config of this run, defaults included\n" +
         plan.config.resolved_yaml();
}

std::vector<std::string> write_outputs(const CampaignPlan& plan, const CompletedGroups& done,
                                       const RunOptions& options, const OutputContext& context,
                                       RunSummary& summary) {
  const auto& dir = options.out_dir;
  // Every table streamed, one group's rows read back at a time.
  // ECSV: the same rows under a header of the columns' specs (output_columns.hpp).
  struct Table {
    std::unique_ptr<twcore::CsvWriter> writer;
    std::vector<std::vector<std::string>> GroupRows::*rows;
    std::string name;
  };
  const twcore::TableFormat format = plan.config.base.output.table_format;
  std::vector<Table> tables;
  for (OutputTable& t : output_tables(plan, context.slit_columns, context.profile_columns)) {
    const TableFile file = table_file(t.stem, t.columns, format);
    tables.push_back(
        {std::make_unique<twcore::CsvWriter>(dir / file.name, std::move(t.columns), file.preamble), t.rows,
         file.name});
  }
  summary.stage_seconds.clear();
  for (std::size_t g = 0; g < done.size(); ++g) {
    const GroupRows rows = done.rows(g);
    for (Table& t : tables)
      for (const auto& row : rows.*t.rows) t.writer->add_row(row);
    for (const auto& [stage, s] : rows.stage_seconds) summary.stage_seconds[stage] += s;
  }
  std::vector<std::string> outputs;
  for (Table& t : tables) {
    t.writer->commit();
    outputs.emplace_back(t.name);
  }
  remove_other_format_tables(dir, outputs, format);
  if (plan.config.base.output.maps) outputs.push_back("maps/");
  bool intrinsic = false;
  for (const auto& t : plan.tasks) intrinsic = intrinsic || t.config.uses_intrinsic();
  if (intrinsic) outputs.push_back("intrinsic/");
  twcore::write_text_atomically(dir / "resolved_config.yaml",
                                resolved_config_text(plan, options.version, options.git_hash));
  outputs.push_back("resolved_config.yaml");

  summary.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - context.start).count();

  std::string j = "{\n";
  j += "  \"program\": \"twmock\",\n";
  j += "  \"version\": " + json_quote(options.version) + ",\n";
  j += "  \"git_hash\": " + json_quote(options.git_hash) + ",\n";
  // The journal's hash of the resolved config (FNV-1a), for the report.
  char hash[17];
  std::snprintf(hash, sizeof hash, "%016" PRIx64, plan.config_hash);
  j += "  \"config_hash\": " + json_quote(hash) + ",\n";
  j += "  \"command\": " + json_quote(options.command_line) + ",\n";
  j += "  \"config_file\": " + json_quote(plan.config.source) + ",\n";
  j += "  \"start_time\": " + json_quote(context.start_time) + ",\n";
  j += "  \"end_time\": " + json_quote(utc_now_iso8601()) + ",\n";
  j += "  \"wall_seconds\": " + config_text(summary.wall_seconds) + ",\n";
  j += "  \"task_count\": " + std::to_string(plan.tasks.size()) + ",\n";
  j += "  \"group_count\": " + std::to_string(plan.groups.size()) + ",\n";
  j += "  \"tasks_resumed\": " + std::to_string(summary.n_recovered) + ",\n";
  j += "  \"mpi_ranks\": " + std::to_string(context.n_ranks) + ",\n";
  j += "  \"threads\": " + std::to_string(context.n_threads) + ",\n";
  j += "  \"machine\": " + json_quote(machine_text()) + ",\n";
  if (!options.fft_plans.empty()) j += "  \"fft_plans\": " + json_quote(options.fft_plans) + ",\n";
  j += "  \"stage_seconds\": {";
  bool first = true;
  for (const auto& [stage, s] : summary.stage_seconds) {
    j += std::string(first ? "" : ",") + "\n    " + json_quote(stage) + ": " + config_text(s);
    first = false;
  }
  j += "\n  },\n  \"sweep_axes\": [";
  for (std::size_t a = 0; a < plan.config.axes.size(); ++a)
    j += std::string(a ? ", " : "") + "{\"key\": " + json_quote(plan.config.axes[a].path) +
         ", \"count\": " + std::to_string(plan.config.axes[a].values.size()) + "}";
  j += "],\n  \"outputs\": [";
  for (std::size_t k = 0; k < outputs.size(); ++k) j += std::string(k ? ", " : "") + json_quote(outputs[k]);
  j += "],\n  \"truth\": " + truth_json(plan.config.base);
  j += ",\n  \"config\": ";
  // Indent the resolved config by two spaces.
  const std::string cfg = plan.config.resolved_json();
  for (const char c : cfg) j += c == '\n' ? std::string("\n  ") : std::string(1, c);
  j += "\n}\n";
  twcore::write_text_atomically(dir / "manifest.json", j);
  outputs.push_back("manifest.json");
  return outputs;
}

}  // namespace detail
}  // namespace pipelines
