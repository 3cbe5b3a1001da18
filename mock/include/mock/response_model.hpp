#pragma once
// The response galaxy (model.kind: response): test particles on orbits in a
// rotating bar potential. An exponential disk of tracers starts on nearly
// circular orbits in a cored logarithmic potential (the kinematic model's
// rotation curve), a quadrupole bar turning at Omega_b grows smoothly from
// zero, and the orbits are integrated (leapfrog) until they have phase-mixed
// in the steady bar. The potential is steady in the frame turning at
// Omega_b, so a phase-mixed set of orbits is too: the tracers' density turns
// at exactly Omega_b, yet, unlike mock::GalaxyModel, it is made of orbits,
// with resonances, an m = 2 response that extends beyond the bar and
// isophotes that are not ellipses. docs/MODEL.md, "The response galaxy".
#include <vector>

#include "mock/galaxy_model_params.hpp"
#include "mock/particles.hpp"

namespace mock {

class ResponseModel {
 public:
  // Validates params (kind must be response).
  explicit ResponseModel(const GalaxyModelParams& params);
  const GalaxyModelParams& params() const { return params_; }
  double pattern_speed() const { return params_.omega_bar_kms_kpc; }  // km/s/kpc

  // Particles at the end of the integration (grow + settle), in the disk
  // frame with the bar along +x (as GalaxyModel::sample()); type 2, equal
  // masses summing to disk_mass_msun. Seeded by params().seed; bit-identical
  // for any number of OpenMP threads (each particle has its own random stream
  // and is integrated alone).
  ParticleSet sample() const;
  // Snapshots `later_gyr` after the end (each >= 0, ascending), in the same
  // frame: the bar is then at Omega_b * later from +x. One integration serves
  // them all.
  std::vector<ParticleSet> sample_at(const std::vector<double>& later_gyr) const;

  // The potential with the bar fully grown along +x (km^2/s^2), and the
  // Jacobi integral E_J = v^2 / 2 + Phi - Omega_b (x v_y - y v_x) of a
  // particle in the frame where the bar lies at `bar_angle_rad` from +x:
  // conserved along every orbit once the bar has stopped growing.
  double potential(double x, double y, double z) const;
  double jacobi_energy(double x, double y, double z, double vx, double vy, double vz,
                       double bar_angle_rad) const;

 private:
  GalaxyModelParams params_;
};

// The built-in galaxy that params.kind names: GalaxyModel(params).sample()
// or ResponseModel(params).sample().
ParticleSet sample_builtin_galaxy(const GalaxyModelParams& params);

}  // namespace mock
