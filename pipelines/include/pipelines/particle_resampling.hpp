#pragma once
// Particle-noise error bars of a TW measurement on a simulation: the
// particles are resampled, each replica re-observed exactly as the task was
// (projection, PSF, rebinning, unit conversion, recasting, the task's
// Voronoi bins) and re-measured; the spread of the replicas is the error bar
// (twcore::apply_resamples). Slit-based estimates cannot see this noise: a
// particle realisation's large-scale fluctuations in the outer disk enter
// every (long) slit alike (docs/TW_METHOD.md, "Uncertainties"). Lives in
// pipelines because it needs both the particles and the TW method.
//
//  - jackknife (default for simulations): the particles split into K random
//    groups; replica k is the view without group k. The maps are linear in
//    the particles, so the K groups are deposited in one pass over all
//    particles (each group on its own grid, Projector::project_groups)
//    and replica k = (sum - group k) K / (K - 1): one deposit, K PSF
//    transforms and K TW measurements per task. The replicas are observed
//    on the spaxel grid (deposit to spaxels, PSF sampled per spaxel), an
//    approximation of the task's fine grid that only
//    enters through the replicas' spread.
//  - bootstrap (on request): N particles drawn with replacement, re-projected
//    per draw (a full observation per draw).
// Replicas carry no photometric noise (re-drawing it per replica would add
// noise the jackknife multiplies by K - 1); with error maps the noise enters
// through the Monte Carlo over FLUX_ERR / VEL_ERR, added in quadrature.
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <vector>

#include "mock/fine_grid.hpp"
#include "mock/observation_options.hpp"
#include "mock/observe.hpp"
#include "mock/particles.hpp"
#include "mock/projector.hpp"
#include "mock/psf_convolver.hpp"
#include "mock/view.hpp"
#include "mock/voronoi.hpp"
#include "twcore/field_of_view.hpp"
#include "twcore/tw_method.hpp"

namespace pipelines {

// How a task observed its particles (all referenced objects outlive the sampler).
struct TaskObservation {
  const mock::ViewParams* view = nullptr;
  const mock::FineGrid* grid = nullptr;
  const mock::ObservationOptions* observation = nullptr;
  mock::PsfConvolver* convolver = nullptr;
  const mock::VoronoiResult* bins = nullptr;   // the task's Voronoi bins (binned tasks only)
  const twcore::FieldOfView* field = nullptr;  // the instrument's field (masked as the task's maps)
};

// Whether the jackknife's replicas are linear (Resampling::sums) for these
// options: tw.uncertainty.resampling linear and no radial TW among the methods.
bool linear_jackknife(const twcore::UncertaintyOptions& u, std::span<const twcore::TwMethod> methods);

// Draw `draw` of the bootstrap: particle i drawn c_i times keeps its
// coordinates with mass c_i m_i (the maps are linear in mass, so this is the
// resampled set); particles never drawn are left out. Seeded by (seed, draw).
void bootstrap_particles(const mock::ParticleSet& in, unsigned long long seed, unsigned long long draw,
                         mock::ParticleSet& out);

// One per thread: owns its projection buffers and the last particle set's groups.
// Each function returns measure_tw_core(replica, core) of every replica, for
// a twcore::Resampling of measure_tw.
class ParticleResampler {
 public:
  // The delete-a-group jackknife (K = groups >= 2; empty if fewer particles).
  std::vector<twcore::TwResult> jackknife(const mock::ParticleSet& particles, const TaskObservation& task,
                                          int groups, const twcore::TwOptions& core);
  // The same keeping the split of `particles` into groups for the next task
  // on the same set (a campaign's tasks share their particles): the shared
  // pointer keeps the set alive, so the split can never be stale.
  std::vector<twcore::TwResult> jackknife(const std::shared_ptr<const mock::ParticleSet>& particles,
                                          const TaskObservation& task, int groups,
                                          const twcore::TwOptions& core);
  // The jackknife's replicas as their sums over `slits` (and over the slits
  // cut at bar_end_kpc when > 0), for twcore::Resampling::sums: the same
  // replica maps, not measured (linear resampling, docs/TW_METHOD.md).
  std::vector<twcore::ReplicaSums> jackknife_sums(const mock::ParticleSet& particles,
                                                  const TaskObservation& task, int groups,
                                                  unsigned long long seed,
                                                  std::span<const twcore::Slit> slits, double bar_end_kpc);
  std::vector<twcore::ReplicaSums> jackknife_sums(const std::shared_ptr<const mock::ParticleSet>& particles,
                                                  const TaskObservation& task, int groups,
                                                  unsigned long long seed,
                                                  std::span<const twcore::Slit> slits, double bar_end_kpc);
  // The bootstrap (draws >= 2), each draw on the task's own fine grid.
  std::vector<twcore::TwResult> bootstrap(const mock::ParticleSet& particles, const TaskObservation& task,
                                          int draws, const twcore::TwOptions& core);

  // The task's view of the particles as a razor-thin disk with in-plane
  // motions only (mock::ViewParams::thin_disk), on the task's own fine grid
  // (its level is compared, not a spread), without photometric noise.
  twcore::TwResult thin_disk(const mock::ParticleSet& particles, const TaskObservation& task,
                             const twcore::TwOptions& core);

  // The resamplings tw.uncertainty asks for (particle_groups,
  // n_particle_bootstrap, thin_disk_check), as twcore::measure_tw takes them: the executor's
  // task and the Python module's measure alike. The seconds they take are
  // added to *seconds if given. `task` and this resampler must outlive them.
  // With tw.uncertainty.resampling linear (and no twr among `methods`) the
  // jackknife is a linear one (linear_jackknife).
  std::vector<twcore::Resampling> resamplings(const std::shared_ptr<const mock::ParticleSet>& particles,
                                              const TaskObservation& task,
                                              const twcore::UncertaintyOptions& u,
                                              std::span<const twcore::TwMethod> methods,
                                              double* seconds = nullptr);

  // A replica's maps from its spaxel sums (public for tests).
  static twcore::MapSet replica_maps(const TaskObservation& task, const mock::SpaxelSums& sums,
                                     long long n_particles);

 private:
  void assign_groups(const mock::ParticleSet& particles, unsigned long long seed, int groups);
  void use_groups(const std::shared_ptr<const mock::ParticleSet>& particles, unsigned long long seed,
                  int groups);
  // Every replica's maps in turn: one grouped deposit, one PSF transform per group.
  void for_each_replica(const mock::ParticleSet& particles, const TaskObservation& task, int groups,
                        const std::function<void(const twcore::MapSet&)>& f);
  std::vector<twcore::TwResult> measured(const mock::ParticleSet& particles, const TaskObservation& task,
                                         int groups, const twcore::TwOptions& core);
  std::vector<twcore::ReplicaSums> summed(const mock::ParticleSet& particles, const TaskObservation& task,
                                          int groups, std::span<const twcore::Slit> slits,
                                          double bar_end_kpc);
  mock::SpaxelSums project(const mock::ParticleSet& particles, const TaskObservation& task,
                           const mock::FineGrid& grid);

  mock::Projector projector_;
  mock::FineMaps fine_;
  std::vector<mock::FineMaps> group_fine_;  // per group, reused from task to task
  std::vector<std::uint8_t> group_;  // the jackknife group of each particle of group_source_ (assign_groups)
  mock::GroupCounts group_counts_;   // their counts and maxima
  std::shared_ptr<const mock::ParticleSet> group_source_;
  unsigned long long group_seed_ = 0;
  int group_count_ = 0;
};

}  // namespace pipelines
