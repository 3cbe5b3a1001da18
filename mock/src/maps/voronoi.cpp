// Voronoi binning driver: pixels -> accretion -> tessellation -> connected
// bins -> per-bin S/N and flags (mock/voronoi.hpp).
#include "mock/voronoi.hpp"

#include <cmath>
#include <cstddef>
#include <string>

#include "twcore/error.hpp"
#include "voronoi_detail.hpp"

namespace mock {

void VoronoiOptions::validate(const std::string& path) const {
  auto fail = [&](const std::string& key, double value, const char* expected) {
    throw twcore::ConfigError(path + "." + key + " = " + std::to_string(value) + ": " + expected);
  };
  if (!(target_sn > 0.0) || !std::isfinite(target_sn))
    fail("target_sn", target_sn, "must be a finite number > 0");
  if (!(max_roundness > 0.0) || !std::isfinite(max_roundness))
    fail("max_roundness", max_roundness, "must be > 0");
  if (!(success_fraction >= 0.0 && success_fraction <= 1.0))
    fail("success_fraction", success_fraction, "must be in [0, 1]");
  if (max_iterations < 0) fail("max_iterations", max_iterations, "must be >= 0");
}

std::vector<int> VoronoiResult::flagged_bins() const {
  std::vector<int> out;
  for (std::size_t b = 0; b < bins.size(); ++b) {
    if (bins[b].flag != BinFlag::ok) out.push_back(static_cast<int>(b));
  }
  return out;
}

VoronoiResult voronoi_bin(int nx, int ny, const SignalNoise& sn, std::span<const std::uint8_t> mask,
                          const VoronoiOptions& options) {
  options.validate("voronoi");
  const std::size_t n_cells = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);
  if (nx <= 0 || ny <= 0 || sn.signal.size() != n_cells || sn.noise.size() != n_cells ||
      (!mask.empty() && mask.size() != n_cells)) {
    throw twcore::InputError("voronoi_bin: grid " + std::to_string(nx) + "x" + std::to_string(ny) + " but " +
                             std::to_string(sn.signal.size()) + " signal, " +
                             std::to_string(sn.noise.size()) + " noise and " + std::to_string(mask.size()) +
                             " mask values: each must have one value per spaxel");
  }
  const detail::PixelSet px = detail::make_pixel_set(nx, ny, sn, mask);
  VoronoiResult result;
  result.bin_id.assign(n_cells, -1);
  if (px.size() == 0) return result;

  detail::Partition part = detail::accrete_bins(px, options);
  const detail::IterationReport report = detail::tessellate(px, options, part);
  result.n_iterations = report.n_iterations;
  result.converged = report.converged;
  detail::connect_bins(px, part);

  // Per-bin sums; drop empty bins and renumber in order.
  const std::size_t nb = static_cast<std::size_t>(part.n_bins);
  std::vector<double> s(nb, 0.0), n2(nb, 0.0), sx(nb, 0.0), sy(nb, 0.0);
  std::vector<int> cnt(nb, 0);
  for (int p = 0; p < px.size(); ++p) {
    const auto i = static_cast<std::size_t>(p);
    const auto b = static_cast<std::size_t>(part.bin_of[i]);
    s[b] += px.s[i];
    n2[b] += px.n2[i];
    sx[b] += px.x[i];
    sy[b] += px.y[i];
    ++cnt[b];
  }
  std::vector<int> new_id(nb, -1);
  for (std::size_t b = 0; b < nb; ++b) {
    if (cnt[b] == 0) continue;
    new_id[b] = static_cast<int>(result.bins.size());
    VoronoiBin bin;
    bin.n_spaxels = cnt[b];
    bin.x_pix = sx[b] / cnt[b];
    bin.y_pix = sy[b] / cnt[b];
    bin.signal = s[b];
    bin.noise = std::sqrt(n2[b]);
    bin.sn = s[b] / bin.noise;
    bin.flag = bin.sn >= options.target_sn                              ? BinFlag::ok
               : bin.sn >= options.success_fraction * options.target_sn ? BinFlag::below_target
                                                                        : BinFlag::failed;
    result.bins.push_back(bin);
  }
  for (int p = 0; p < px.size(); ++p) {
    const auto i = static_cast<std::size_t>(p);
    result.bin_id[static_cast<std::size_t>(px.cell_of_pixel[i])] =
        new_id[static_cast<std::size_t>(part.bin_of[i])];
  }
  return result;
}

VoronoiResult voronoi_bin_maps(twcore::MapSet& maps, const SignalNoise& sn, const VoronoiOptions& options,
                               BinAverage average) {
  maps.validate("voronoi_bin_maps");
  VoronoiResult result = voronoi_bin(maps.nx(), maps.ny(), sn, maps.mask, options);
  apply_voronoi_bins(maps, result, average);
  return result;
}

VoronoiResult voronoi_bin_maps(twcore::MapSet& maps, const BinningOptions& binning,
                               const NoiseOptions& noise) {
  if (binning.target_sn == 0.0) return {};
  VoronoiOptions options;
  options.target_sn = binning.target_sn;
  options.method = binning.weighted ? VoronoiMethod::wvt : VoronoiMethod::cvt;
  // Counts in ADU are electrons / gain: the same conversion with a gain of 1.
  NoiseOptions counting = noise;
  if (binning.counts == PoissonCounts::adu) counting.gain_e_per_adu = 1.0;
  const SignalNoise sn = binning.sn_from_noise_map
                             ? noise_map_signal_noise(maps)
                             : poisson_signal_noise(maps, counting, PoissonTerms::source);
  return voronoi_bin_maps(maps, sn, options, binning.average);
}

}  // namespace mock
