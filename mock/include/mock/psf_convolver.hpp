#pragma once
// FFT convolution of fine maps with a PSF kernel (paper Eqs. 6-7: the caller
// convolves Sigma and V*Sigma, never V). The FFTW plans, the kernel
// transforms and the work buffers are cached in a PsfConvolver the caller
// owns and reuses across views, seeings and threads.
//
// convolve() is the exact linear convolution at every pixel of the map
// (flux that leaves the map is lost, none wraps around); convolve_rebin()
// is exact on its window. Every member may be called concurrently from
// several threads. Errors: twcore::ConfigError for bad ConvolverOptions,
// InputError for maps of different shapes or a window outside them,
// NumericalError when FFTW cannot plan or export/import wisdom.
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
