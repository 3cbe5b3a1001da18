#pragma once
// The built-in barred galaxy: a disk whose density pattern turns rigidly at
// Omega_b and satisfies the continuity equation exactly, so that the
// Tremaine-Weinberg identity holds by construction (docs/MODEL.md derives it).
// Optionally a second, spiral population with its own pattern speed.
#include "mock/galaxy_model_params.hpp"
#include "mock/particles.hpp"
#include "mock/view.hpp"
#include "twcore/maps.hpp"

namespace mock {

// Sky grid of the analytic (razor-thin, particle-free) maps.
struct AnalyticGrid {
  int nx = 101;
  int ny = 101;
  double spaxel_arcsec = 0.4;
  double distance_mpc = 100.0;
  int supersample = 4;  // sub-samples per spaxel side, averaged (flux-weighted for V)
};

class GalaxyModel {
 public:
  // Validates params; params.kind must be kinematic (ResponseModel otherwise).
  explicit GalaxyModel(const GalaxyModelParams& params);
  const GalaxyModelParams& params() const { return params_; }

  // Number of populations: 1 (bar disk) or 2 (with the spiral).
  int n_populations() const;
  double pattern_speed(int population) const;  // km/s/kpc

  // Disk-plane fields at t = 0, bar along +x, inertial frame; (x, y) in kpc.
  // population = -1 gives the total (mean velocity mass-weighted), 0 the bar
  // disk, 1 the spiral (only when params().spiral.enabled); anything else
  // throws twcore::ConfigError. The mean velocity lies in the disk plane.
  double surface_density(double x, double y, int population = -1) const;                      // Msun/kpc^2
  void mean_velocity(double x, double y, double& vx, double& vy, int population = -1) const;  // km/s

  // Particle realisation (seeded by params().seed), type 2 (disk) for the bar
  // population and type 4 for the spiral population; n_particles split in
  // proportion to mass, equal masses within a population. Bit-identical for
  // any number of OpenMP threads.
  ParticleSet sample() const;

  // Projected surface density and V_los of the razor-thin model on a sky
  // grid (twcore::view_matrix conventions, dPA included); flux in Msun per
  // spaxel, V flux-weighted over the sub-pixels, centre at the grid centre
  // ((nx-1)/2, (ny-1)/2); geometry.pa_disk_deg = view.pa_disk_deg (the assumed
  // PA); provenance.omega_true_kms_kpc = Omega_b (Omega_s for population 1).
  // An edge-on view (|cos i| < 1e-6) has no razor-thin map: ConfigError.
  twcore::MapSet analytic_maps(const ViewParams& view, const AnalyticGrid& grid, int population = -1) const;

 private:
  GalaxyModelParams params_;
};

}  // namespace mock
