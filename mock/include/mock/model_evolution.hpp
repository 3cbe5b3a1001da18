#pragma once
// The built-in galaxy at a time t (docs/MODEL.md, "The model at a time t"):
// each population's pattern turned by its own pattern speed (Omega_b t for
// the bar, Omega_s t for the spiral), each particle carried along its
// population's mean flow, which is steady in the frame turning with the
// pattern and conserves mass (continuity), so the particles keep sampling
// the model's density. A series of such snapshots has known pattern speeds.
#include "mock/galaxy_model.hpp"
#include "mock/particles.hpp"

namespace mock {

// particles: a realisation at t = 0 (GalaxyModel::sample(): type 2 the bar
// population, type 4 the spiral one). Returns them at time t_gyr (any sign):
// positions advanced along the mean flow (exactly, by solving the orbit
// equation in the pattern frame, when the population has no radial
// streaming; by fourth-order Runge-Kutta steps of at most 0.01 rad in the
// pattern frame otherwise), velocities = the mean field at the new position
// plus each particle's own random part at t = 0; z and v_z unchanged.
// InputError for a particle type that is not one of the model's populations.
ParticleSet model_at_time(const GalaxyModel& model, const ParticleSet& particles, double t_gyr);

}  // namespace mock
