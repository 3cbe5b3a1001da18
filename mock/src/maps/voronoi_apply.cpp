// Replacing binned spaxels by luminosity-weighted bin averages (Zou et al.
// Sect. 4.3): FLUX -> bin total / n, VEL -> sum(F+ V) / sum(F+) with F+ =
// max(F, 0), so with non-negative fluxes the sums of F and F V over a bin are
// unchanged. BinAverage chooses which of the two is averaged.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "mock/voronoi.hpp"
#include "twcore/error.hpp"

namespace mock {

void apply_voronoi_bins(twcore::MapSet& maps, const VoronoiResult& result, BinAverage average) {
  const std::size_t n = maps.flux.size();
  if (result.bin_id.size() != n) {
    throw twcore::InputError("apply_voronoi_bins: " + std::to_string(result.bin_id.size()) + " bin ids for " +
                             std::to_string(n) + " spaxels: expected one per spaxel");
  }
  const bool bin_flux = average != BinAverage::velocity;
  const bool bin_velocity = average != BinAverage::flux;
  const std::size_t nb = result.bins.size();
  std::vector<double> f(nb, 0.0), fp(nb, 0.0), fv(nb, 0.0), fq(nb, 0.0), e2(nb, 0.0), ve2(nb, 0.0);
  std::vector<double> cnt(nb, 0.0);
  const auto flux = maps.flux.values();
  const auto vel = maps.velocity.values();
  for (std::size_t i = 0; i < n; ++i) {
    const int b = result.bin_id[i];
    if (b < 0) continue;
    if (static_cast<std::size_t>(b) >= nb) {
      throw twcore::InputError("apply_voronoi_bins: bin id " + std::to_string(b) + " at spaxel " +
                               std::to_string(i) + ": expected < " + std::to_string(nb));
    }
    const auto k = static_cast<std::size_t>(b);
    f[k] += flux[i];
    // Velocity weights: as in recasting (recast.hpp), a negative
    // (sky-subtracted) flux gets no weight, so the bin's V stays a convex
    // combination of its spaxels' V instead of blowing up where sum F ~ 0.
    const double w = std::max(flux[i], 0.0);
    fp[k] += w;
    fv[k] += w * vel[i];
    if (maps.dispersion) {
      const double d = maps.dispersion->values()[i];
      fq[k] += w * (d * d + vel[i] * vel[i]);
    }
    if (maps.flux_err) e2[k] += maps.flux_err->values()[i] * maps.flux_err->values()[i];
    if (maps.velocity_err) {
      const double e = w * maps.velocity_err->values()[i];
      ve2[k] += e * e;
    }
    cnt[k] += 1.0;
  }
  std::vector<double> mean_v(nb, 0.0), mean_d(nb, 0.0), verr(nb, 0.0);
  for (std::size_t k = 0; k < nb; ++k) {
    // A bin without positive flux has no luminosity-weighted velocity; V = 0
    // there rather than 0/0 (such bins are flagged failed).
    if (!(fp[k] > 0.0)) continue;
    mean_v[k] = fv[k] / fp[k];
    mean_d[k] = std::sqrt(std::max(fq[k] / fp[k] - mean_v[k] * mean_v[k], 0.0));
    verr[k] = std::sqrt(ve2[k]) / fp[k];
  }
  // The LOSVD cube holds spectra: it is binned whenever the kinematics are.
  std::vector<double> losvd_sum;
  const std::size_t nchan = maps.losvd && bin_velocity ? static_cast<std::size_t>(maps.losvd->nchan) : 0;
  if (nchan > 0) {
    losvd_sum.assign(nb * nchan, 0.0);
    for (std::size_t c = 0; c < nchan; ++c) {
      for (std::size_t i = 0; i < n; ++i) {
        const int b = result.bin_id[i];
        if (b >= 0) losvd_sum[static_cast<std::size_t>(b) * nchan + c] += maps.losvd->data[c * n + i];
      }
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    const int b = result.bin_id[i];
    if (b < 0) continue;
    const auto k = static_cast<std::size_t>(b);
    if (bin_flux) {
      flux[i] = f[k] / cnt[k];
      if (maps.flux_err) maps.flux_err->values()[i] = std::sqrt(e2[k]) / cnt[k];
    }
    if (bin_velocity) {
      vel[i] = mean_v[k];
      if (maps.dispersion) maps.dispersion->values()[i] = mean_d[k];
      if (maps.velocity_err) maps.velocity_err->values()[i] = verr[k];
      for (std::size_t c = 0; c < nchan; ++c) maps.losvd->data[c * n + i] = losvd_sum[k * nchan + c] / cnt[k];
    }
  }
  maps.bin_id = result.bin_id;
  maps.n_bins = static_cast<int>(nb);
}

}  // namespace mock
