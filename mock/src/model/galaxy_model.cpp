// The disk-plane fields of the built-in galaxy (population.hpp holds the
// formulas; docs/MODEL.md derives them).
#include "mock/galaxy_model.hpp"

#include <string>

#include "model/model_internal.hpp"
#include "twcore/error.hpp"

namespace mock {

GalaxyModel::GalaxyModel(const GalaxyModelParams& params) : params_(params) {
  params_.validate("model");
  // The response galaxy has no kinematic fields to evaluate (response_model.hpp).
  if (params_.kind != ModelKind::kinematic)
    throw twcore::ConfigError(
        "GalaxyModel: model.kind is response: use mock::ResponseModel or mock::sample_builtin_galaxy");
}

int GalaxyModel::n_populations() const { return params_.spiral.enabled ? 2 : 1; }

double GalaxyModel::pattern_speed(int population) const {
  detail::check_population(*this, population, "GalaxyModel::pattern_speed", false);
  return population == 0 ? params_.omega_bar_kms_kpc : params_.spiral.omega_kms_kpc;
}

double GalaxyModel::surface_density(double x, double y, int population) const {
  detail::check_population(*this, population, "GalaxyModel::surface_density", true);
  const auto pops = detail::make_populations(params_);
  if (population >= 0) return pops[static_cast<std::size_t>(population)].sigma(x, y);
  double s = 0.0;
  for (const auto& p : pops) s += p.sigma(x, y);
  return s;
}

void GalaxyModel::mean_velocity(double x, double y, double& vx, double& vy, int population) const {
  detail::check_population(*this, population, "GalaxyModel::mean_velocity", true);
  const auto pops = detail::make_populations(params_);
  if (population >= 0) {
    pops[static_cast<std::size_t>(population)].mean_velocity(x, y, vx, vy);
    return;
  }
  detail::total_mean_velocity(pops, x, y, vx, vy);
}

namespace detail {

std::vector<Population> make_populations(const GalaxyModelParams& p) {
  std::vector<Population> pops;
  pops.emplace_back(p, Population::Kind::bar);
  if (p.spiral.enabled) pops.emplace_back(p, Population::Kind::spiral);
  return pops;
}

void check_population(const GalaxyModel& model, int population, const char* where, bool allow_total) {
  const int n = model.n_populations();
  if (population >= (allow_total ? -1 : 0) && population < n) return;
  throw twcore::ConfigError(std::string(where) + ": population = " + std::to_string(population) +
                            ": expected " + (allow_total ? "-1 (total) or " : "") + "0.." +
                            std::to_string(n - 1) + " (the model has " + std::to_string(n) +
                            (n == 1 ? " population; model.spiral.enabled is false)" : " populations)"));
}

double total_mean_velocity(const std::vector<Population>& pops, double x, double y, double& vx, double& vy) {
  // Mass-weighted mean of the populations' mean fields: the total flux
  // Sigma v is then the sum of the populations' fluxes.
  double s_tot = 0.0, fx = 0.0, fy = 0.0;
  for (const auto& p : pops) {
    double px = 0.0, py = 0.0;
    p.mean_velocity(x, y, px, py);
    const double s = p.sigma(x, y);
    s_tot += s;
    fx += s * px;
    fy += s * py;
  }
  if (s_tot > 0.0) {
    vx = fx / s_tot;
    vy = fy / s_tot;
  } else {
    // Beyond the disk: no mass, report the bar population's (circular) field.
    pops.front().mean_velocity(x, y, vx, vy);
  }
  return s_tot;
}

}  // namespace detail
}  // namespace mock
