#pragma once
// LOSVD cube mode: the mass-weighted histogram of the particles'
// line-of-sight velocities per fine pixel, each channel PSF-convolved and
// rebinned to spaxels like Sigma (the input of the Merrifield & Kuijken 1995
// TW variant), and per-spaxel moments / Gaussian fits of a cube.
//
// Channels: n = ceil(2 v_max / channel) of width `channel_kms`, centred on
// V = 0 (v_min_kms = -n channel / 2). Particles outside [v_min, -v_min) are
// dropped and counted (CubeStats), not piled into the edge channels (which
// would bias the wings of the LOSVD); collapsing the cube gives the flux map
// exactly when none is dropped.
// Memory: the result is n_channels x spaxels doubles (15 MB for 120 channels
// of 125^2 spaxels); the work space is ~32 bytes per particle plus ~32 bytes
// per fine pixel per thread (18 MB for the default 745^2 grid). No fine cube
// is stored.
#include <cstdint>
#include <vector>

#include "mock/fine_grid.hpp"
#include "mock/observation_options.hpp"
#include "mock/particles.hpp"
#include "mock/psf_convolver.hpp"
#include "mock/view.hpp"
#include "twcore/maps.hpp"

namespace mock {

struct CubeStats {
  long long n_deposited = 0;
  long long n_outside_grid = 0;      // dropped: outside the fine grid
  long long n_outside_channels = 0;  // dropped: |V_los| beyond the channels
};

// Spaxel LOSVD cube of one view (Msun per spaxel per channel).
twcore::LosvdCube observe_cube(const ParticleSet& particles, const ViewParams& view, const FineGrid& grid,
                               DepositScheme scheme, const CubeOptions& cube, const PsfOptions& psf,
                               PsfConvolver& convolver, CubeStats* stats = nullptr);

// Per-spaxel moments over the channel centres: flux = sum L, V = sum v L /
// flux, dispersion = sqrt(max(0, sum v^2 L / flux - V^2)) (no correction for
// the channel width). Each particle's velocity is within half a channel of
// its channel centre, so |V_cube - V_map| <= channel_kms / 2. Spaxels with
// flux <= 1e-10 of the peak get V = dispersion = 0 and mask 0.
struct CubeMoments {
  twcore::Image flux;
  twcore::Image velocity;
  twcore::Image dispersion;
  std::vector<std::uint8_t> mask;
};
CubeMoments cube_moments(const twcore::LosvdCube& cube);

// Per-spaxel least-squares fit of a Gaussian integrated over each channel,
// L_c = F [Phi((v_hi - V) / s) - Phi((v_lo - V) / s)] (Levenberg-Marquardt
// from the moments). mask 0 where there is no flux or the fit fails.
struct GaussianFitMaps {
  twcore::Image flux;        // F
  twcore::Image velocity;    // V, km/s
  twcore::Image dispersion;  // s, km/s
  std::vector<std::uint8_t> mask;
};
GaussianFitMaps fit_gaussian_losvd(const twcore::LosvdCube& cube);

}  // namespace mock
