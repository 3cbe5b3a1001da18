// LOSVD cube of one view (cube.hpp). How: the particles are projected once
// (channel, cell and CIC offsets: ~32 bytes per particle) and bucketed by
// channel; the channels are then deposited, convolved and rebinned two at a
// time (one packed complex FFT, psf_convolver.cpp), each thread holding two
// fine maps and one FFT buffer (~4 x 8 bytes per fine pixel). A fine cube
// (n_channels x fine pixels, 530 MB for the defaults) is never formed.
#include "mock/cube.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <string>

#include "mock/psf.hpp"
#include "mock/rebin.hpp"
#include "twcore/error.hpp"
#include "view_transform.hpp"

namespace mock {
namespace {

struct Projected {
  std::vector<std::int32_t> channel;  // -1 = dropped
  std::vector<std::int32_t> cell;     // NGP: the pixel; CIC: the lower-left of four
  std::vector<double> fx, fy;         // CIC offsets in [0, 1)
};

}  // namespace

twcore::LosvdCube observe_cube(const ParticleSet& p, const ViewParams& view, const FineGrid& grid,
                               DepositScheme scheme, const CubeOptions& cube, const PsfOptions& psf,
                               PsfConvolver& convolver, CubeStats* stats) {
  cube.validate("observation.cube");
  const std::size_t np = p.size();
  if (p.mass.size() != np || p.vx.size() != np || p.vy.size() != np || p.vz.size() != np ||
      p.y.size() != np || p.z.size() != np) {
    throw twcore::InputError(
        "particle set: arrays of different lengths: every array must have one value per particle");
  }
  const int nchan = cube.n_channels();
  const int n = grid.n_fine();
  const bool cic = scheme == DepositScheme::cic;
  twcore::LosvdCube out;
  out.nx = grid.n_spaxels;
  out.ny = grid.n_spaxels;
  out.nchan = nchan;
  out.channel_kms = cube.channel_kms;
  out.v_min_kms = -0.5 * nchan * cube.channel_kms;
  out.data.assign(
      static_cast<std::size_t>(nchan) * static_cast<std::size_t>(out.nx) * static_cast<std::size_t>(out.ny),
      0.0);

  // 1. Project every particle once.
  const detail::ViewTransform t(view, grid);
  Projected pr;
  pr.channel.resize(np);
  pr.cell.resize(np);
  if (cic) {
    pr.fx.resize(np);
    pr.fy.resize(np);
  }
  const double inv_dv = 1.0 / cube.channel_kms;
  const auto un = static_cast<unsigned long>(n);
  long long out_grid = 0, out_chan = 0;
#pragma omp parallel for schedule(static) reduction(+ : out_grid, out_chan)
  for (std::size_t i = 0; i < np; ++i) {
    double u, w, v;
    t.apply(p.x[i], p.y[i], p.z[i], p.vx[i], p.vy[i], p.vz[i], u, w, v);
    bool ok;
    long ix, iy;
    if (cic) {
      ix = static_cast<long>(u + 2.0) - 2;
      iy = static_cast<long>(w + 2.0) - 2;
      ok = static_cast<unsigned long>(ix) < un - 1 && static_cast<unsigned long>(iy) < un - 1;
      pr.fx[i] = u - static_cast<double>(ix);
      pr.fy[i] = w - static_cast<double>(iy);
    } else {
      ix = static_cast<long>(u + 2.5) - 2;
      iy = static_cast<long>(w + 2.5) - 2;
      ok = static_cast<unsigned long>(ix) < un && static_cast<unsigned long>(iy) < un;
    }
    // Channel floor((v - v_min) / dv), clamped before conversion.
    const double c = std::min(std::max((v - out.v_min_kms) * inv_dv, -1.0), static_cast<double>(nchan));
    const long ic = static_cast<long>(c + 1.0) - 1;
    const bool in_chan = ic >= 0 && ic < nchan;
    out_grid += ok ? 0 : 1;
    out_chan += (ok && !in_chan) ? 1 : 0;
    pr.cell[i] = ok ? static_cast<std::int32_t>(iy * n + ix) : 0;
    pr.channel[i] = (ok && in_chan) ? static_cast<std::int32_t>(ic) : -1;
  }
  if (stats != nullptr) {
    stats->n_outside_grid = out_grid;
    stats->n_outside_channels = out_chan;
    stats->n_deposited = static_cast<long long>(np) - out_grid - out_chan;
  }

  // 2. Bucket by channel, keeping the particle order (stable counting sort).
  std::vector<std::size_t> start(static_cast<std::size_t>(nchan) + 1, 0);
  for (std::size_t i = 0; i < np; ++i) {
    if (pr.channel[i] >= 0) ++start[static_cast<std::size_t>(pr.channel[i]) + 1];
  }
  for (int c = 0; c < nchan; ++c)
    start[static_cast<std::size_t>(c) + 1] += start[static_cast<std::size_t>(c)];
  std::vector<std::uint32_t> order(start.back());
  {
    std::vector<std::size_t> next(start.begin(), start.end() - 1);
    for (std::size_t i = 0; i < np; ++i) {
      if (pr.channel[i] >= 0)
        order[next[static_cast<std::size_t>(pr.channel[i])]++] = static_cast<std::uint32_t>(i);
    }
  }

  // 3. Channels two at a time: deposit (serially, in particle order, so the
  // result does not depend on the threads), convolve + rebin, store.
  const bool identity = psf_is_identity(psf);
  const auto kernel = identity ? nullptr : convolver.kernel(psf, grid.fine_pixel_arcsec());
  const int o = grid.fov_origin_fine();
  if (kernel && kernel->half_width > o) {
    throw twcore::ConfigError(
        "observation.psf.fwhm_arcsec = " + std::to_string(psf.fwhm_arcsec) +
        ": the PSF does not fit in the fine grid's margin: make the grid with this PSF");
  }
  const BlockWindow window{grid.ratio, o, o, grid.n_spaxels, grid.n_spaxels};
  const std::size_t plane = static_cast<std::size_t>(out.nx) * static_cast<std::size_t>(out.ny);
  const int npairs = (nchan + 1) / 2;
  std::exception_ptr error;
#pragma omp parallel
  {
    twcore::Image fa, fb;  // allocated inside the try: nothing may throw out of the region
#pragma omp for schedule(dynamic, 1)
    for (int pair = 0; pair < npairs; ++pair) {
      try {
        if (fa.empty()) {
          fa = twcore::Image(n, n);
          fb = twcore::Image(n, n);
        }
        const int c0 = 2 * pair;
        const int nc = std::min(2, nchan - c0);
        twcore::Image* fine[2] = {&fa, &fb};
        for (int k = 0; k < nc; ++k) {
          twcore::Image& f = *fine[k];
          std::fill(f.values().begin(), f.values().end(), 0.0);
          double* d = f.data();
          const auto c = static_cast<std::size_t>(c0 + k);
          for (std::size_t j = start[c]; j < start[c + 1]; ++j) {
            const std::uint32_t i = order[j];
            const double m = p.mass[i];
            const auto cell = static_cast<std::size_t>(pr.cell[i]);
            if (!cic) {
              d[cell] += m;
            } else {
              const double fx = pr.fx[i], fy = pr.fy[i];
              const double m00 = m * ((1.0 - fx) * (1.0 - fy)), m10 = m * (fx * (1.0 - fy)),
                           m01 = m * ((1.0 - fx) * fy);
              d[cell] += m00;
              d[cell + 1] += m10;
              d[cell + un] += m01;
              d[cell + un + 1] += m - m00 - m10 - m01;
            }
          }
        }
        std::vector<twcore::Image> coarse;
        if (identity) {
          for (int k = 0; k < nc; ++k)
            coarse.push_back(rebin_block(*fine[k], grid.ratio, o, o, out.nx, out.ny));
        } else {
          const twcore::Image* in[2] = {&fa, &fb};
          coarse = convolver.convolve_rebin(
              *kernel, std::span<const twcore::Image* const>(in, static_cast<std::size_t>(nc)), window);
        }
        for (int k = 0; k < nc; ++k) {
          std::copy(coarse[static_cast<std::size_t>(k)].values().begin(),
                    coarse[static_cast<std::size_t>(k)].values().end(),
                    out.data.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(c0 + k) * plane));
        }
      } catch (...) {
#pragma omp critical(mock_cube_error)
        if (!error) error = std::current_exception();
      }
    }
  }
  if (error) std::rethrow_exception(error);
  return out;
}

}  // namespace mock
