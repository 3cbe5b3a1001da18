#pragma once
// Adaptive Voronoi binning of maps to a target S/N (Zou et al. Sect. 4.3):
// the bin accretion and centroidal Voronoi tessellation (CVT) of Cappellari &
// Copin (2003, MNRAS 342, 345; "CC03", Sects. 4-5), with the weighted
// Voronoi tessellation (WVT) of Diehl & Statler (2006, MNRAS 368, 497) as an
// option. Written from the papers; docs/BINNING.md describes every step and
// where this implementation departs from them.
//
// A bin's S/N is sum(S) / sqrt(sum(N^2)) (CC03 Eq. 2, uncorrelated noise);
// with Poisson noise of the signal (mock/photometry.hpp) that is
// sqrt(total counts), the paper's definition.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "mock/observation_options.hpp"
#include "mock/photometry.hpp"
#include "twcore/maps.hpp"

namespace mock {

enum class VoronoiMethod {
  accretion,  // CC03 bin accretion + reassignment of failed bins only (Sect. 5.1)
  cvt,        // + CVT by Lloyd iterations, density (S/N)^2 (CC03 Sect. 5.2)
  wvt,        // + WVT iterations with bin scale lengths (Diehl & Statler 2006)
};

struct VoronoiOptions {
  double target_sn = 50.0;
  VoronoiMethod method = VoronoiMethod::cvt;
  double max_roundness = 0.3;     // CC03 Sect. 5.1: R = r_max / r_eff - 1
  double success_fraction = 0.8;  // CC03: accreted bins below 0.8 target are dissolved
  int max_iterations = 200;       // Lloyd / WVT iterations at most
  // Throws ConfigError naming `path` (e.g. "observation.binning").
  void validate(const std::string& path) const;
};

enum class BinFlag : std::uint8_t {
  ok = 0,            // S/N >= target
  below_target = 1,  // success_fraction * target <= S/N < target (tessellation scatter)
  failed = 2,        // S/N < success_fraction * target (isolated or faint regions)
};

struct VoronoiBin {
  double x_pix = 0.0;  // geometric centroid, pixel coordinates
  double y_pix = 0.0;
  int n_spaxels = 0;
  double signal = 0.0;  // sum S
  double noise = 0.0;   // sqrt(sum N^2)
  double sn = 0.0;
  BinFlag flag = BinFlag::ok;
};

struct VoronoiResult {
  std::vector<int> bin_id;       // per spaxel (row-major like the maps); -1 = not binned
  std::vector<VoronoiBin> bins;  // indexed by bin id
  int n_iterations = 0;          // tessellation iterations done
  bool converged = true;         // assignment reached a fixed point within max_iterations
  int n_bins() const { return static_cast<int>(bins.size()); }
  std::vector<int> flagged_bins() const;  // ids of bins with flag != ok
};

// Bins an nx x ny grid. Spaxels that are masked (mask non-empty and 0), or
// whose noise is not > 0 or signal/noise not finite, are not binned (-1).
// Spaxels already at or above the target are bins of their own. Bins are
// 4-connected. Deterministic: independent of the OpenMP thread count.
VoronoiResult voronoi_bin(int nx, int ny, const SignalNoise& sn, std::span<const std::uint8_t> mask,
                          const VoronoiOptions& options);

// Replaces each bin's FLUX by the bin's total flux / n spaxels and VEL by the
// mean weighted by max(FLUX, 0) (so with non-negative fluxes sum FLUX and sum
// FLUX*VEL per bin are conserved); SIGMA by the weighted second moment,
// FLUX_ERR by sqrt(sum err^2) / n, the LOSVD by the bin mean; sets bin_id and
// n_bins. `average` = flux keeps VEL, SIGMA, VEL_ERR and the LOSVD per
// spaxel; velocity keeps FLUX and FLUX_ERR. Unbinned spaxels keep their values.
void apply_voronoi_bins(twcore::MapSet& maps, const VoronoiResult& result,
                        BinAverage average = BinAverage::both);

// voronoi_bin on the maps' grid and mask, then apply_voronoi_bins.
VoronoiResult voronoi_bin_maps(twcore::MapSet& maps, const SignalNoise& sn, const VoronoiOptions& options,
                               BinAverage average = BinAverage::both);

// The observation's binning step: S/N from FLUX_ERR if binning.sn_from_noise_map,
// else Poisson of the source counts (PoissonTerms::source, the paper's) in
// electrons or ADU (binning.counts); WVT if binning.weighted, else CVT; bin
// averages as binning.average. Does nothing (n_bins unset) if
// binning.target_sn == 0.
VoronoiResult voronoi_bin_maps(twcore::MapSet& maps, const BinningOptions& binning,
                               const NoiseOptions& noise);

}  // namespace mock
