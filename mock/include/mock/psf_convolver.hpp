#pragma once
// FFT convolution of fine maps with a PSF kernel (paper Eqs. 6-7: Sigma and
// V*Sigma are convolved, never V), with the FFTW plans, the kernel
// transforms and the work buffers cached in an object the caller owns and
// reuses across views, seeings and threads.
//
// - Two real maps share one complex transform (packed as real and imaginary
//   parts: the kernel is real, so the two stay exactly separate); a single
//   map goes through r2c/c2r.
// - Zero padding: the padded size is the smallest 2,3,5,7-smooth even size
//   such that no pixel that is kept receives wrapped-around flux (see
//   padded_size()), so convolve() is the exact linear convolution on the
//   whole map, and convolve_rebin() is exact on its window.
// - convolve_rebin() fuses the convolution with the block-sum rebinning to
//   spaxels: the block sum is one more (box) kernel, and sampling every
//   `ratio`-th pixel is a fold of the spectrum, so the inverse transform is
//   done on the spaxel grid (ratio^2 times smaller).
// - Normalisation: FFTW's transforms are unnormalised; each forward +
//   backward pair is divided by the number of padded pixels once, here.
// - Thread safety: every member may be called concurrently. FFTW planning
//   is not thread-safe and is serialised under one process-wide mutex;
//   execution uses the new-array interface on buffers of the planned
//   alignment.
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "mock/observation_options.hpp"
#include "mock/psf.hpp"
#include "twcore/maps.hpp"

namespace mock {

struct ConvolverOptions {
  // false: FFTW_ESTIMATE plans, chosen from the shape alone, so every
  // process makes the same ones and gives the same bits. true: FFTW_MEASURE
  // plans (~0.3 s each, once per shape; transforms 1.1-1.3x faster,
  // docs/PERFORMANCE.md), chosen by timing, so another process may pick
  // another algorithm (and rounding) unless it imports this one's wisdom.
  bool measure = false;
  // FFTW threads per transform (fftw3_omp; mock/threads.hpp: 0 = OpenMP's
  // default). 1 when the caller parallelises, and to keep the bits: a
  // threaded transform equals the serial one only to rounding.
  int fft_threads = 1;
};

// Output spaxel (I, J) = sum of the fine pixels
// [x0 + ratio I, x0 + ratio (I + 1)) x [y0 + ratio J, y0 + ratio (J + 1)).
struct BlockWindow {
  int ratio = 1;
  int x0 = 0;
  int y0 = 0;
  int nx = 0;  // spaxels
  int ny = 0;
};

class PsfConvolver {
 public:
  explicit PsfConvolver(ConvolverOptions options = {});
  ~PsfConvolver();
  PsfConvolver(const PsfConvolver&) = delete;
  PsfConvolver& operator=(const PsfConvolver&) = delete;

  // The kernel of `psf` on pixels of `pixel_arcsec`, made once and cached.
  std::shared_ptr<const PsfKernel> kernel(const PsfOptions& psf, double pixel_arcsec);

  // Linear convolution of each map (all of one shape) in place, exact at
  // every pixel (flux that leaves the map is lost).
  void convolve(const PsfKernel& kernel, std::span<twcore::Image* const> maps);

  // Convolution followed by block sums over `window` (inside the maps):
  // one spaxel image per map. Exact (to rounding) equal to convolve() then
  // rebin_block(), whatever lies outside the window.
  std::vector<twcore::Image> convolve_rebin(const PsfKernel& kernel,
                                            std::span<const twcore::Image* const> maps,
                                            const BlockWindow& window);

  // Padded FFT length along one axis of n pixels, keeping [keep_begin,
  // keep_begin + keep_len), with a kernel of half-width h, for a length that
  // must be a multiple of `multiple`: the smallest even 2,3,5,7-smooth size
  // >= max(n, n - keep_begin + h, keep_begin + keep_len + h).
  static int padded_size(int n, int keep_begin, int keep_len, int h, int multiple);

  // FFTW's accumulated wisdom (every plan made so far in this process), as
  // text; importing it in another process before planning makes that
  // process's FFTW_MEASURE plans the same algorithms, so its results are
  // identical to the last bit (FFTW reuses wisdom instead of timing).
  static std::string export_wisdom();
  // Throws NumericalError if FFTW rejects the text.
  static void import_wisdom(const std::string& wisdom);

  std::size_t n_cached_plans() const;
  std::size_t n_cached_transforms() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mock
