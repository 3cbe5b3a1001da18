// The config schema as Python sees it: the key list (for keyword arguments
// and their help), "did you mean", and the resolution of overrides into one
// checked RunConfig. Nothing here knows a key by name.
#include <pybind11/stl.h>

#include <optional>

#include "module.hpp"
#include "pipelines/campaign.hpp"
#include "pipelines/config_loader.hpp"
#include "pipelines/config_schema.hpp"
#include "pipelines/tasks.hpp"
#include "twcore/error.hpp"

namespace twmock_python {

namespace {

// The loader names an override by its origin ("--set view.incl = -5: ...");
// a keyword argument has no such origin: the key path alone, as in a file.
std::string without_set_origin(std::string message) {
  const std::string origin = "--set ";
  if (message.compare(0, origin.size(), origin) == 0) message.erase(0, origin.size());
  return message;
}

}  // namespace

pipelines::RunConfig resolve_config(const std::vector<std::string>& sets, const std::string& context) {
  pipelines::ConfigOverrides overrides;
  overrides.sets = sets;
  pipelines::CampaignConfig config;
  try {
    config = pipelines::load_campaign_config(std::nullopt, overrides);
  } catch (const twcore::ConfigError& e) {
    throw twcore::ConfigError(without_set_origin(e.what()));
  }
  if (!config.axes.empty()) {
    const auto& a = config.axes.front();
    throw twcore::ConfigError(a.path + " is a sweep of " + std::to_string(a.values.size()) +
                              " values: " + context + " takes one value (twmock.run runs sweeps)");
  }
  config.source = context;
  // The planner's checks (cross-key constraints, the fine grid's size) and
  // its derived values (the noise and uncertainty seeds of a one-task run).
  pipelines::CampaignPlan plan = pipelines::plan_campaign(config);
  return std::move(plan.tasks.at(0).config);
}

namespace {

int checked_threads(int threads) {
  if (threads < 0) throw twcore::ConfigError("threads = " + std::to_string(threads) + ": must be >= 0");
  if (threads > pipelines::max_thread_count())
    throw twcore::ConfigError("threads = " + std::to_string(threads) +
                              ": must be <= " + std::to_string(pipelines::max_thread_count()) +
                              " (4 per hardware thread of this machine)");
  return threads;
}

}  // namespace

ThreadsGuard::ThreadsGuard(int threads) : scoped_(checked_threads(threads)) {}

void bind_config(py::module_& m) {
  m.def(
      "_schema",
      [] {
        py::list out;
        for (const auto& f : pipelines::config_schema()) {
          py::dict d;
          d["path"] = f.path;
          d["type"] = f.type;
          d["unit"] = f.unit;
          d["help"] = f.help;
          d["range_sweep"] = f.range_sweep;
          out.append(d);
        }
        return out;
      },
      "Every config key: path, type, unit, help (pipelines::config_schema(), docs/CONFIG.md).");
  m.def("_did_you_mean", &pipelines::did_you_mean, py::arg("key"), py::arg("candidates"));
  m.def(
      "_resolved",
      [](const std::vector<std::string>& sets, const std::string& context) {
        // The resolved value of every key, as resolved_config.yaml has it.
        pipelines::CampaignConfig c;
        c.base = resolve_config(sets, context);
        py::dict out;
        for (const auto& f : pipelines::config_schema()) out[py::str(f.path)] = f.emit(c.base).to_text();
        return out;
      },
      py::arg("sets"), py::arg("context"),
      "The canonical text of every key after the overrides (for Python's defaults and docs).");
}

}  // namespace twmock_python
