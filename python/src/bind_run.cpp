// twmock.run (a campaign, exactly `twmock run`: the same loader, planner,
// executor and outputs) and twmock.intrinsic (exactly `twmock intrinsic`),
// both stopped by Ctrl-C and followed by a progress callback
// (interruptible.hpp).
#include <pybind11/stl.h>

#include <optional>

#include "interruptible.hpp"
#include "module.hpp"
#include "pipelines/campaign.hpp"
#include "pipelines/config_loader.hpp"
#include "pipelines/config_schema.hpp"
#include "pipelines/executor.hpp"
#include "pipelines/intrinsic.hpp"
#include "pipelines/tasks.hpp"
#include "twcore/error.hpp"
#include "twmock_version.hpp"

namespace twmock_python {

void bind_run(py::module_& m) {
  m.def(
      "_run",
      [](const std::optional<std::string>& config_path, const std::vector<std::string>& sets,
         const std::vector<std::string>& snapshots, const std::string& out, bool resume, bool quiet,
         int threads, const std::string& fft_wisdom, bool fft_measure, const py::object& progress) {
        if (threads < 0 || threads > pipelines::max_thread_count())
          throw twcore::ConfigError("threads = " + std::to_string(threads) + ": expected 0 (all cores) to " +
                                    std::to_string(pipelines::max_thread_count()) +
                                    " (4 per hardware thread of this machine)");
        pipelines::ConfigOverrides overrides;
        overrides.sets = sets;
        overrides.snapshots = snapshots;
        const pipelines::CampaignConfig config = pipelines::load_campaign_config(
            config_path ? std::optional<std::filesystem::path>(*config_path) : std::nullopt, overrides);
        const pipelines::CampaignPlan plan = pipelines::plan_campaign(config);
        pipelines::RunOptions options;
        options.out_dir = out.empty() ? config.base.output.dir : out;
        options.resume = resume;
        options.quiet = quiet;
        options.threads = threads;
        options.fft_wisdom_file = fft_wisdom;
        options.version = TWMOCK_VERSION;
        options.git_hash = TWMOCK_GIT_HASH;
        options.command_line = "twmock.run(" + (config_path ? *config_path : std::string("dict")) + ")";
        pipelines::ExecutorSettings settings;
        settings.out_dir = options.out_dir;
        // FFTW_ESTIMATE plans unless asked (`twmock run --fft-measure`, or a wisdom file).
        settings.measure_fft = fft_measure || !fft_wisdom.empty();
        options.fft_plans = settings.measure_fft ? "FFTW_MEASURE" : "FFTW_ESTIMATE";
        settings.version = TWMOCK_VERSION;
        settings.git_hash = TWMOCK_GIT_HASH;
        pipelines::RunSummary s;
        run_interruptible(
            [&](const StepHook& hook) {
              options.on_progress = hook;
              s = pipelines::run_campaign(plan, pipelines::make_pipeline_executor_factory(settings), options);
            },
            progress, "twmock.run");
        py::dict d;
        d["out"] = options.out_dir.string();
        d["n_tasks"] = s.n_tasks;
        d["n_recovered"] = s.n_recovered;
        d["wall_seconds"] = s.wall_seconds;
        d["stage_seconds"] = s.stage_seconds;
        return d;
      },
      py::arg("config"), py::arg("sets"), py::arg("snapshots"), py::arg("out"), py::arg("resume"),
      py::arg("quiet"), py::arg("threads"), py::arg("fft_wisdom"), py::arg("fft_measure"),
      py::arg("progress") = py::none());

  m.def(
      "_intrinsic",
      [](const std::vector<std::string>& snapshots, const std::vector<std::string>& read_sets,
         const std::optional<std::string>& out, const py::object& progress, const py::kwargs& kw) {
        pipelines::IntrinsicInputs in;
        for (const auto& s : snapshots) {
          const auto files = pipelines::expand_snapshot_glob(s);
          in.snapshots.insert(in.snapshots.end(), files.begin(), files.end());
        }
        if (in.snapshots.empty()) throw twcore::ConfigError("twmock.intrinsic: no snapshot given");
        std::vector<std::string> sets = read_sets;
        sets.push_back("snapshot.path=" + in.snapshots.front());
        in.read = resolve_config(sets, "twmock.intrinsic").snapshot.read;
        mock::IntrinsicOptions& o = in.options;
        // Keyword arguments named as the options of `twmock intrinsic`.
        const std::vector<std::string> names = {
            "method",       "times_gyr",         "time_unit_gyr", "time_unit", "bar_length",
            "omega_region", "annulus_width_kpc", "r_max_kpc",     "min_a2",    "phase_tolerance_deg",
            "a2_fraction",  "asymmetric_drift",  "all_modes"};
        bool all_modes = false;
        for (const auto& item : kw) {
          const std::string k = py::str(item.first);
          const py::handle v = item.second;
          if (v.is_none()) continue;
          if (k == "method")
            in.method = mock::parse_pattern_speed_method(v.cast<std::string>());
          else if (k == "times_gyr")
            in.times_gyr = v.cast<std::vector<double>>();
          else if (k == "time_unit_gyr")
            in.time_unit_gyr = v.cast<double>();
          else if (k == "time_unit") {
            in.time_unit = v.cast<std::string>();
            pipelines::check_time_unit(in.time_unit, "twmock.intrinsic: time_unit");
          } else if (k == "bar_length")
            o.bar_length_criterion = v.cast<std::string>();
          else if (k == "omega_region")
            o.omega_region = v.cast<std::string>();
          else if (k == "annulus_width_kpc")
            o.annulus_width_kpc = v.cast<double>();
          else if (k == "r_max_kpc")
            o.r_max_kpc = v.cast<double>();
          else if (k == "min_a2")
            o.bar.min_a2 = v.cast<double>();
          else if (k == "phase_tolerance_deg")
            o.length.phase_tolerance_deg = v.cast<double>();
          else if (k == "a2_fraction")
            o.length.a2_fraction = v.cast<double>();
          else if (k == "asymmetric_drift")
            o.asymmetric_drift = v.cast<bool>();
          else if (k == "all_modes")
            all_modes = v.cast<bool>();
          else
            throw twcore::ConfigError("twmock.intrinsic: unknown keyword '" + k + "'" +
                                      pipelines::did_you_mean(k, names));
        }
        std::vector<std::string> notes;
        pipelines::IntrinsicProvenance pv;
        pv.program_version = TWMOCK_VERSION;
        pv.git_hash = TWMOCK_GIT_HASH;
        pv.command = "twmock.intrinsic()";
        pv.snapshots = in.snapshots;
        pv.all_modes = all_modes;
        std::string json;
        run_interruptible(
            [&](const StepHook& hook) {
              in.progress = hook;
              const mock::IntrinsicReport report = pipelines::run_intrinsic(in, &notes);
              json = pipelines::intrinsic_json(report, o, pv);
              if (out) pipelines::write_intrinsic_outputs(report, o, *out, pv);
            },
            progress, "twmock.intrinsic");
        py::dict d;
        d["json"] = json;
        d["notes"] = notes;
        return d;
      },
      py::arg("snapshots"), py::arg("read_sets"), py::arg("out"), py::arg("progress") = py::none());
}

}  // namespace twmock_python
