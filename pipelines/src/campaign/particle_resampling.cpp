#include "pipelines/particle_resampling.hpp"

#include <algorithm>
#include <chrono>

#include "mock/photometry.hpp"
#include "mock/recast.hpp"
#include "twcore/block_rng.hpp"

namespace pipelines {

namespace {

// splitmix64 as a hash: the first output of the stream started at x.
std::uint64_t splitmix64(std::uint64_t x) { return twcore::splitmix64(x); }

}  // namespace

namespace {

// twcore::slit_sums of a whole-spaxel footprint (aligned, irregular) at its
// usable length and at the cut length together, one pass over the cells, in
// the same order of operations; a replica has no error maps.
void whole_cell_sums(const twcore::Slit& slit, const twcore::MapSet& maps, double cut_kpc,
                     twcore::SlitSums& full, twcore::SlitSums* cut) {
  const double l = slit.half_length_kpc, lc = std::min(cut_kpc, slit.half_length_kpc);
  const double* f = maps.flux.data();
  const double* v = maps.velocity.data();
  for (const twcore::SlitCell& cell : slit.cells) {
    if (!(cell.x_lo_kpc >= -l && cell.x_hi_kpc <= l)) continue;
    const double wf = cell.weight * f[cell.index];
    const double x = cell.x_kpc, vi = v[cell.index];
    full.sigma += wf;
    full.x_sigma += wf * x;
    full.v_sigma += wf * vi;
    ++full.n_cells;
    if (cut && cell.x_lo_kpc >= -lc && cell.x_hi_kpc <= lc) {
      cut->sigma += wf;
      cut->x_sigma += wf * x;
      cut->v_sigma += wf * vi;
      ++cut->n_cells;
    }
  }
}

}  // namespace

bool linear_jackknife(const twcore::UncertaintyOptions& u, std::span<const twcore::TwMethod> methods) {
  // The radial TW's replicas need their own maps (its bins are solved per replica).
  return u.resampling == twcore::ParticleResampling::linear &&
         std::find(methods.begin(), methods.end(), twcore::TwMethod::twr) == methods.end();
}

void bootstrap_particles(const mock::ParticleSet& in, unsigned long long seed, unsigned long long draw,
                         mock::ParticleSet& out) {
  const std::size_t n = in.size();
  twcore::BlockRng rng(seed, 0x7077, draw);  // the same draws with every standard library
  std::vector<std::uint32_t> count(n, 0);
  for (std::size_t k = 0; k < n; ++k) ++count[rng.bounded(n)];
  out.resize(0);
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i)
    if (count[i] > 0)
      out.push_back(in.x[i], in.y[i], in.z[i], in.vx[i], in.vy[i], in.vz[i],
                    in.mass[i] * static_cast<float>(count[i]), in.type[i]);
}

mock::SpaxelSums ParticleResampler::project(const mock::ParticleSet& particles, const TaskObservation& task,
                                            const mock::FineGrid& grid) {
  projector_.project(particles, *task.view, grid, task.observation->deposit, false, fine_);
  return mock::convolve_and_rebin(fine_, task.observation->psf, *task.convolver);
}

twcore::MapSet ParticleResampler::replica_maps(const TaskObservation& task, const mock::SpaxelSums& sums,
                                               long long n_particles) {
  const mock::ObservationOptions& o = *task.observation;
  twcore::MapSet maps = mock::assemble_maps(sums, *task.grid, *task.view, o.psf, n_particles);
  if (task.field) twcore::apply_field_of_view(maps, *task.field);
  mock::NoiseOptions units_only = o.noise;
  units_only.enabled = false;
  mock::apply_photometry(maps, units_only);
  if (o.recast) maps = mock::recast_to_major_axis(maps);
  if (task.bins) mock::apply_voronoi_bins(maps, *task.bins);
  return maps;
}

void ParticleResampler::assign_groups(const mock::ParticleSet& particles, unsigned long long seed, int groups) {
  // Group of particle i: splitmix64(splitmix64(seed) ^ i) % groups, a hash
  // of (seed, i): random, not spatial; the hash of the seed taken once.
  const std::size_t n = particles.size();
  group_.resize(n);
  const std::uint64_t h = splitmix64(seed);
  const auto k = static_cast<std::uint64_t>(groups);
  if ((k & (k - 1)) == 0) {  // x % 2^j == x & (2^j - 1): no division per particle
    for (std::size_t i = 0; i < n; ++i)
      group_[i] = static_cast<std::uint8_t>(splitmix64(h ^ static_cast<std::uint64_t>(i)) & (k - 1));
  } else {
    for (std::size_t i = 0; i < n; ++i)
      group_[i] = static_cast<std::uint8_t>(splitmix64(h ^ static_cast<std::uint64_t>(i)) % k);
  }
  group_counts_ = mock::count_groups(particles, group_, groups);  // the deposit's scales, for every view
}

void ParticleResampler::use_groups(const std::shared_ptr<const mock::ParticleSet>& particles,
                                   unsigned long long seed, int groups) {
  if (group_source_ != particles || group_seed_ != seed || group_count_ != groups) {
    assign_groups(*particles, seed, groups);
    group_source_ = particles;
    group_seed_ = seed;
    group_count_ = groups;
  }
}

std::vector<twcore::TwResult> ParticleResampler::jackknife(const mock::ParticleSet& particles,
                                                           const TaskObservation& task, int groups,
                                                           const twcore::TwOptions& core) {
  if (groups < 2 || particles.size() < static_cast<std::size_t>(groups)) return {};
  group_source_.reset();
  assign_groups(particles, core.uncertainty.seed, groups);
  return measured(particles, task, groups, core);
}

std::vector<twcore::TwResult> ParticleResampler::jackknife(
    const std::shared_ptr<const mock::ParticleSet>& particles, const TaskObservation& task, int groups,
    const twcore::TwOptions& core) {
  if (groups < 2 || particles->size() < static_cast<std::size_t>(groups)) return {};
  use_groups(particles, core.uncertainty.seed, groups);
  return measured(*particles, task, groups, core);
}

std::vector<twcore::ReplicaSums> ParticleResampler::jackknife_sums(const mock::ParticleSet& particles,
                                                                   const TaskObservation& task, int groups,
                                                                   unsigned long long seed,
                                                                   std::span<const twcore::Slit> slits,
                                                                   double bar_end_kpc) {
  if (groups < 2 || particles.size() < static_cast<std::size_t>(groups)) return {};
  group_source_.reset();
  assign_groups(particles, seed, groups);
  return summed(particles, task, groups, slits, bar_end_kpc);
}

std::vector<twcore::ReplicaSums> ParticleResampler::jackknife_sums(
    const std::shared_ptr<const mock::ParticleSet>& particles, const TaskObservation& task, int groups,
    unsigned long long seed, std::span<const twcore::Slit> slits, double bar_end_kpc) {
  if (groups < 2 || particles->size() < static_cast<std::size_t>(groups)) return {};
  use_groups(particles, seed, groups);
  return summed(*particles, task, groups, slits, bar_end_kpc);
}

std::vector<twcore::TwResult> ParticleResampler::measured(const mock::ParticleSet& particles,
                                                          const TaskObservation& task, int groups,
                                                          const twcore::TwOptions& core) {
  std::vector<twcore::TwResult> replicas;
  replicas.reserve(static_cast<std::size_t>(groups));
  for_each_replica(particles, task, groups, [&](const twcore::MapSet& maps) {
    replicas.push_back(twcore::measure_tw_core(maps, core));
  });
  return replicas;
}

std::vector<twcore::ReplicaSums> ParticleResampler::summed(const mock::ParticleSet& particles,
                                                           const TaskObservation& task, int groups,
                                                           std::span<const twcore::Slit> slits,
                                                           double bar_end_kpc) {
  std::vector<twcore::ReplicaSums> replicas;
  replicas.reserve(static_cast<std::size_t>(groups));
  for_each_replica(particles, task, groups, [&](const twcore::MapSet& maps) {
    twcore::ReplicaSums r;
    r.full.resize(slits.size());
    if (bar_end_kpc > 0.0) r.bar_end.resize(slits.size());
    for (std::size_t k = 0; k < slits.size(); ++k) {
      const twcore::Slit& sl = slits[k];
      if (sl.footprint == twcore::SlitFootprint::exact) {  // cut cells are clipped again
        r.full[k] = twcore::slit_sums(sl, maps);
        if (bar_end_kpc > 0.0) r.bar_end[k] = twcore::slit_sums(sl, maps, bar_end_kpc);
      } else {
        whole_cell_sums(sl, maps, bar_end_kpc, r.full[k], bar_end_kpc > 0.0 ? &r.bar_end[k] : nullptr);
      }
    }
    replicas.push_back(std::move(r));
  });
  return replicas;
}

void ParticleResampler::for_each_replica(const mock::ParticleSet& particles, const TaskObservation& task,
                                         int groups, const std::function<void(const twcore::MapSet&)>& f) {
  // The replicas are observed on the spaxel grid itself (deposit straight to
  // spaxels, the PSF sampled per spaxel): their spread is what is used, not
  // their level, and this costs a fraction of the fine grid (with NGP the
  // spaxel sums before the PSF are the same). All groups are deposited in
  // one pass over the particles, each on its own grid.
  mock::FineGrid coarse = *task.grid;
  coarse.ratio = 1;
  projector_.project_groups(particles, group_, group_counts_, *task.view, coarse, task.observation->deposit,
                            false, group_fine_);
  std::vector<mock::SpaxelSums> part;
  part.reserve(static_cast<std::size_t>(groups));
  for (const mock::FineMaps& g : group_fine_)
    part.push_back(mock::convolve_and_rebin(g, task.observation->psf, *task.convolver));
  mock::SpaxelSums total = part[0];
  for (int g = 1; g < groups; ++g) {
    for (std::size_t k = 0; k < total.sigma.size(); ++k) {
      total.sigma.data()[k] += part[static_cast<std::size_t>(g)].sigma.data()[k];
      total.vsigma.data()[k] += part[static_cast<std::size_t>(g)].vsigma.data()[k];
    }
  }
  const double scale = groups / (groups - 1.0);  // the replica's mass back to the whole set's
  const auto n_particles = static_cast<long long>(particles.size());
  mock::SpaxelSums s = total;
  for (int g = 0; g < groups; ++g) {
    const mock::SpaxelSums& p = part[static_cast<std::size_t>(g)];
    for (std::size_t k = 0; k < s.sigma.size(); ++k) {
      s.sigma.data()[k] = scale * (total.sigma.data()[k] - p.sigma.data()[k]);
      s.vsigma.data()[k] = scale * (total.vsigma.data()[k] - p.vsigma.data()[k]);
    }
    const mock::FineMaps& fm = group_fine_[static_cast<std::size_t>(g)];
    const long long n = n_particles - (fm.n_deposited + fm.n_dropped);  // the particles not in group g
    f(replica_maps(task, s, n));
  }
}

std::vector<twcore::TwResult> ParticleResampler::bootstrap(const mock::ParticleSet& particles,
                                                           const TaskObservation& task, int draws,
                                                           const twcore::TwOptions& core) {
  if (draws < 2) return {};
  std::vector<twcore::TwResult> replicas;
  replicas.reserve(static_cast<std::size_t>(draws));
  mock::ParticleSet resampled;
  for (int d = 0; d < draws; ++d) {
    bootstrap_particles(particles, core.uncertainty.seed, static_cast<unsigned long long>(d), resampled);
    replicas.push_back(twcore::measure_tw_core(
        replica_maps(task, project(resampled, task, *task.grid), static_cast<long long>(particles.size())),
        core));
  }
  return replicas;
}

twcore::TwResult ParticleResampler::thin_disk(const mock::ParticleSet& particles, const TaskObservation& task,
                                              const twcore::TwOptions& core) {
  mock::ViewParams thin = *task.view;
  thin.thin_disk = true;
  TaskObservation t = task;
  t.view = &thin;
  return twcore::measure_tw_core(
      replica_maps(t, project(particles, t, *task.grid), static_cast<long long>(particles.size())), core);
}

std::vector<twcore::Resampling> ParticleResampler::resamplings(
    const std::shared_ptr<const mock::ParticleSet>& particles, const TaskObservation& task,
    const twcore::UncertaintyOptions& u, std::span<const twcore::TwMethod> methods, double* seconds) {
  auto timed = [seconds](auto&& replicas) {
    const auto t0 = std::chrono::steady_clock::now();
    auto r = replicas();
    if (seconds) *seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return r;
  };
  std::vector<twcore::Resampling> out;
  if (u.particle_groups > 0 && linear_jackknife(u, methods)) {
    twcore::Resampling r;
    r.sums = [=, this](std::span<const twcore::Slit> slits, double bar_end_kpc) {
      return timed(
          [&] { return jackknife_sums(particles, task, u.particle_groups, u.seed, slits, bar_end_kpc); });
    };
    out.push_back(std::move(r));
  } else if (u.particle_groups > 0) {
    out.push_back({twcore::ErrorMethod::particle_jackknife, [=, this](const twcore::TwOptions& core) {
                     return timed([&] { return jackknife(particles, task, u.particle_groups, core); });
                   }});
  }
  if (u.n_particle_bootstrap > 0)
    out.push_back({twcore::ErrorMethod::particle_bootstrap, [=, this](const twcore::TwOptions& core) {
                     return timed([&] { return bootstrap(*particles, task, u.n_particle_bootstrap, core); });
                   }});
  if (u.thin_disk_check)
    out.push_back({twcore::ErrorMethod::none,
                   [=, this](const twcore::TwOptions& core) {
                     return timed([&] { return std::vector{thin_disk(*particles, task, core)}; });
                   },
                   true});
  return out;
}

}  // namespace pipelines
