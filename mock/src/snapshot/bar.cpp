// The m = 2 Fourier term of the face-on mass distribution: bar strength A2,
// bar phase, their radial profiles, and the alignment of the bar with +x.
#include <algorithm>
#include <cmath>
#include <vector>

#include "intrinsic/fourier_sum.hpp"
#include "mock/snapshot_tools.hpp"
#include "snapshot/snapshot_detail.hpp"
#include "twcore/error.hpp"

namespace mock {

using detail::cat;

BarPhase bar_phase(const ParticleSet& p, double r_max_kpc, double r_min_kpc) {
  twcore::require<twcore::ConfigError>(
      r_max_kpc > r_min_kpc && r_min_kpc >= 0.0,
      cat("bar_phase: radii [", r_min_kpc, ", ", r_max_kpc, ") kpc: expected 0 <= r_min < r_max"));
  const double edges[2] = {r_min_kpc, r_max_kpc};
  const detail::FourierSum s = detail::annulus_sums(p, edges, 2).front();
  BarPhase b;
  b.a2 = s.m2.a2();
  b.phase_rad = 0.5 * s.m2.phi2();
  b.n = s.n();
  b.mass = s.mass();
  return b;
}

double align_bar(ParticleSet& p, double r_max_kpc) {
  const BarPhase b = bar_phase(p, r_max_kpc);
  if (!(b.mass > 0.0))
    throw twcore::NumericalError(
        cat("align_bar: no mass within R < ", r_max_kpc, " kpc: cannot measure the bar phase"));
  const double angle = -b.phase_rad;
  rotate_about_z(p, angle);
  return angle;
}

std::vector<A2Annulus> a2_profile(const ParticleSet& p, std::span<const double> edges) {
  twcore::require<twcore::ConfigError>(edges.size() >= 2, "a2_profile: need at least two annulus edges");
  for (std::size_t k = 0; k + 1 < edges.size(); ++k)
    twcore::require<twcore::ConfigError>(
        edges[k] >= 0.0 && edges[k + 1] > edges[k],
        cat("a2_profile: edges[", k + 1, "] = ", edges[k + 1], ": edges must be >= 0 and increasing"));
  const std::vector<detail::FourierSum> sums = detail::annulus_sums(p, edges, 2);
  std::vector<A2Annulus> out(sums.size());
  for (std::size_t k = 0; k < sums.size(); ++k) {
    out[k].r_inner_kpc = edges[k];
    out[k].r_outer_kpc = edges[k + 1];
    out[k].n = sums[k].n();
    out[k].mass = sums[k].mass();
    out[k].a2 = sums[k].m2.a2();
    out[k].phase_rad = 0.5 * sums[k].m2.phi2();
  }
  return out;
}

std::vector<A2Annulus> a2_profile(const ParticleSet& p, double r_max_kpc, int n_annuli) {
  twcore::require<twcore::ConfigError>(r_max_kpc > 0.0 && n_annuli >= 1,
                                       cat("a2_profile: r_max = ", r_max_kpc, " kpc, ", n_annuli,
                                           " annuli: expected r_max > 0 and at least one annulus"));
  std::vector<double> edges(static_cast<std::size_t>(n_annuli) + 1);
  for (int k = 0; k <= n_annuli; ++k) edges[static_cast<std::size_t>(k)] = r_max_kpc * k / n_annuli;
  return a2_profile(p, edges);
}

A2Annulus a2_maximum(const ParticleSet& p, double r_max_kpc, int n_annuli, std::size_t min_count) {
  A2Annulus best;
  for (const A2Annulus& a : a2_profile(p, r_max_kpc, n_annuli))
    if (a.n >= min_count && a.n > 0 && (best.n == 0 || a.a2 > best.a2)) best = a;
  return best;
}

}  // namespace mock
