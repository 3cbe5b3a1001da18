#pragma once
// Shared helpers of the scientific validation suite (paper Sect. 4 checks on
// the built-in galaxy): particle sets sampled once per executable and reused,
// one mock view with the paper's defaults (100 Mpc, 0.4" spaxels, 2" seeing,
// no photometric noise unless asked), TW with the paper's defaults, and
// summary statistics.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "mock/galaxy_model.hpp"
#include "mock/observe.hpp"
#include "pipelines/particle_resampling.hpp"
#include "twcore/tw_method.hpp"

namespace science {

inline constexpr double omega_b = 36.3;  // GalaxyModelParams default, km/s/kpc

struct SampleKey {
  unsigned long long seed = 1;
  double bar_streaming = 0.0;
  bool spiral = false;
  long long n_particles = 1000000;
  auto tie() const { return std::tie(seed, bar_streaming, spiral, n_particles); }
  bool operator<(const SampleKey& o) const { return tie() < o.tie(); }
};

inline mock::GalaxyModelParams model_params(const SampleKey& k) {
  mock::GalaxyModelParams p;
  p.seed = k.seed;
  p.bar_streaming = k.bar_streaming;
  p.spiral.enabled = k.spiral;
  p.n_particles = k.n_particles;
  return p;
}

// The particle set of a model, sampled once per executable (1e6 particles:
// ~0.5 s and 29 MB each).
inline const mock::ParticleSet& particles(const SampleKey& k = {}) {
  static std::map<SampleKey, std::unique_ptr<mock::ParticleSet>> cache;
  auto& slot = cache[k];
  if (!slot) slot = std::make_unique<mock::ParticleSet>(mock::GalaxyModel(model_params(k)).sample());
  return *slot;
}

// One convolver for the executable (FFTW_ESTIMATE: many shapes, no timing).
inline mock::PsfConvolver& convolver() {
  static mock::PsfConvolver c({false, 1});
  return c;
}

// Paper defaults (Sect. 3.2): 100 Mpc, 0.4" spaxels, Gaussian 2" FWHM.
inline mock::ObservationOptions paper_observation() {
  mock::ObservationOptions o;
  o.noise.enabled = false;
  return o;
}

inline twcore::MapSet view_maps(const mock::ParticleSet& p, const mock::ViewParams& v,
                                const mock::ObservationOptions& o = paper_observation()) {
  return mock::observe(p, v, o, convolver());
}

inline mock::ViewParams view(double phi, double incl, double pa = 90.0, double dpa = 0.0) {
  mock::ViewParams v;
  v.phi_bar_deg = phi;
  v.incl_deg = incl;
  v.pa_disk_deg = pa;
  v.dpa_deg = dpa;
  return v;
}

// Paper TW defaults (1.2" slits, 10 kpc half-length, inner slits, Xc/Vsys
// fitted); the bar angle is known for a mock, as the campaign executor sets it.
inline twcore::TwOptions paper_tw(double phi_bar_deg) {
  twcore::TwOptions t;
  t.phi_bar_deg = phi_bar_deg;
  return t;
}

// Omega_p of one method, or nullopt when undefined.
inline std::optional<double> omega(const twcore::TwResult& r, const std::string& method) {
  const twcore::MethodResult* m = r.method(method);
  if (!m || !m->omega_p) return std::nullopt;
  return m->omega_p;
}

// Omega_p of a view with paper defaults (NaN-free: nullopt if undefined).
inline std::optional<double> measure(const mock::ParticleSet& p, const mock::ViewParams& v,
                                     const std::string& method, const mock::ObservationOptions& o,
                                     twcore::TwOptions t) {
  const twcore::MapSet maps = view_maps(p, v, o);
  return omega(twcore::measure_tw_core(maps, t), method);
}

// measure_tw with the default error bar of a campaign task (the executor's
// particle jackknife, tw.uncertainty.particle_groups groups, its replicas
// linear or re-observed as tw.uncertainty.resampling says) and, with n_bootstrap > 0, the particle
// bootstrap too.
inline twcore::TwResult measure_with_particle_errors(const mock::ParticleSet& p, const mock::ViewParams& v,
                                                     const twcore::TwOptions& t,
                                                     const mock::ObservationOptions& o = paper_observation(),
                                                     int n_bootstrap = 0) {
  const twcore::MapSet maps = view_maps(p, v, o);
  const mock::FineGrid grid = mock::make_fine_grid(o);
  const pipelines::TaskObservation task{&v, &grid, &o, &convolver(), nullptr};
  pipelines::ParticleResampler resampler;
  std::vector<twcore::Resampling> r;
  if (pipelines::linear_jackknife(t.uncertainty, t.methods)) {  // tw.uncertainty.resampling: linear
    twcore::Resampling linear;
    linear.sums = [&](std::span<const twcore::Slit> slits, double bar_end_kpc) {
      return resampler.jackknife_sums(p, task, t.uncertainty.particle_groups, t.uncertainty.seed, slits,
                                      bar_end_kpc);
    };
    r.push_back(std::move(linear));
  } else {
    r.push_back({twcore::ErrorMethod::particle_jackknife, [&](const twcore::TwOptions& core) {
                   return resampler.jackknife(p, task, t.uncertainty.particle_groups, core);
                 }});
  }
  if (n_bootstrap > 0)
    r.push_back({twcore::ErrorMethod::particle_bootstrap, [&](const twcore::TwOptions& core) {
                   return resampler.bootstrap(p, task, n_bootstrap, core);
                 }});
  return twcore::measure_tw(maps, t, r);
}

inline double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

inline double mean(const std::vector<double>& v) {
  double s = 0.0;
  for (const double x : v) s += x;
  return v.empty() ? 0.0 : s / static_cast<double>(v.size());
}

// Sample standard deviation (n - 1); 0 for fewer than two values.
inline double stddev(const std::vector<double>& v) {
  if (v.size() < 2) return 0.0;
  const double m = mean(v);
  double s = 0.0;
  for (const double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / static_cast<double>(v.size() - 1));
}

// The seeds used to estimate particle noise (independent realisations).
inline const std::vector<unsigned long long>& noise_seeds() {
  static const std::vector<unsigned long long> s = {1, 2, 3, 4, 5};
  return s;
}

// Numbers for docs/VALIDATION.md go to stdout, one line each.
template <class... Args>
void report(const char* fmt, Args... args) {
  std::printf(fmt, args...);
  std::printf("\n");
  std::fflush(stdout);
}

}  // namespace science
