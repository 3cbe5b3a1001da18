#pragma once
// A campaign's tasks: the Cartesian product of the sweep axes, in a fixed
// order (the first axis outermost), grouped so that every task of a group
// shares one fine-grid projection (same snapshot or model, view and
// projection keys). The group is the unit of work handed to a thread or an
// MPI rank; task ids and output order never depend on scheduling.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "pipelines/config_loader.hpp"
#include "pipelines/run_config.hpp"

namespace pipelines {

struct Task {
  std::size_t id = 0;
  std::vector<std::size_t> point;    // index along each axis
  RunConfig config;                  // base + this point, noise seed derived
  std::optional<double> omega_true;  // km/s/kpc: the model's, or snapshot.omega_true
};

struct TaskGroup {
  std::size_t first = 0;  // tasks [first, last)
  std::size_t last = 0;
  std::size_t size() const { return last - first; }
};

struct CampaignPlan {
  CampaignConfig config;
  std::vector<Task> tasks;
  std::vector<TaskGroup> groups;
  std::uint64_t config_hash = 0;  // of the resolved config, for --resume

  // Text of axis `a` at task `t` (a CSV cell).
  std::string axis_label(const Task& t, std::size_t a) const { return config.axes[a].label(t.point[a]); }
};

// Expands and validates every task (the libraries' validate() with the key
// paths). Throws ConfigError naming the task's parameters on a bad
// combination, and (check_campaign_memory) when the campaign's output rows
// would need more memory than the machine has available.
CampaignPlan plan_campaign(const CampaignConfig& config);
// ConfigError with the estimate when the plan's rows (held until the outputs
// are written) would need more than available_bytes.
void check_campaign_memory(const CampaignPlan& plan, double available_bytes);
// Memory a new process can count on: MemAvailable (Linux), else all of it.
double available_memory_bytes();
// "12.3 GB", for messages.
std::string gigabytes(double bytes);

// 64-bit FNV-1a, and SplitMix64's finaliser (Steele et al. 2014) to mix it.
std::uint64_t fnv1a64(const std::string& text, std::uint64_t h = 1469598103934665603ULL);
std::uint64_t mix64(std::uint64_t x);

// Seed of a task's noise: a hash of the base seed and the task's swept
// parameter values (path=value), so it is the same whatever thread, rank or
// order runs it.
std::uint64_t task_seed(std::uint64_t base_seed, const std::vector<std::string>& parameters);

// True if a swept key enters the noise seed: the keys that make the observed
// map (snapshot or model, view, projection, seeing) and observation.noise.*.
// The analysis keys (binning, recasting, slits, TW) do not, so the tasks of
// one view at S/N 0, 200, 400 or with and without recasting observe one noise
// realisation and their differences are paired.
bool shapes_noise(const std::string& path);

}  // namespace pipelines
