// FFT convolution with cached FFTW plans and kernel transforms (psf_convolver.hpp).
// How:
// - Two real maps share one complex transform (packed as real and imaginary
//   parts: the kernel is real, so the two stay exactly separate); a single
//   map goes through r2c/c2r.
// - Zero padding: the padded size is the smallest 2,3,5,7-smooth even size
//   such that no pixel that is kept receives wrapped-around flux
//   (padded_size()), which makes the circular convolution the linear one.
// - convolve_rebin() fuses the convolution with the block-sum rebinning to
//   spaxels: the block sum is one more (box) kernel, and sampling every
//   `ratio`-th pixel is a fold of the spectrum, so the inverse transform is
//   done on the spaxel grid (ratio^2 times smaller).
// - Normalisation: FFTW's transforms are unnormalised; each forward +
//   backward pair is divided by the number of padded pixels once, here.
// - Thread safety: FFTW planning is not thread-safe and is serialised under
//   one process-wide mutex; execution uses the new-array interface on
//   buffers of the planned alignment.
#include "mock/psf_convolver.hpp"

#include <fftw3.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <map>
#include <mutex>
#include <new>
#include <string>
#include <tuple>
#include <type_traits>

#include "mock/rebin.hpp"
#include "mock/threads.hpp"
#include "twcore/error.hpp"

namespace mock {
namespace {

// FFTW's planner (and plan destruction) is not thread-safe, across every
// object of the process: one mutex serialises them all.
std::mutex& planner_mutex() {
  static std::mutex m;
  return m;
}

struct FftwFree {
  void operator()(double* p) const noexcept { fftw_free(p); }
};
using Buffer = std::unique_ptr<double[], FftwFree>;

Buffer allocate(std::size_t n_doubles) {
  auto* p = static_cast<double*>(fftw_malloc(sizeof(double) * n_doubles));
  if (p == nullptr) throw std::bad_alloc();
  return Buffer(p);
}

struct PlanDestroy {
  void operator()(fftw_plan p) const noexcept {
    const std::lock_guard<std::mutex> lock(planner_mutex());
    fftw_destroy_plan(p);
  }
};
using Plan = std::unique_ptr<std::remove_pointer_t<fftw_plan>, PlanDestroy>;

enum class Kind { forward, backward, r2c, c2r };

fftw_complex* as_complex(double* p) { return reinterpret_cast<fftw_complex*>(p); }

// The new-array execute functions require the alignment the plan was made
// with; every buffer here comes from fftw_malloc, as did the planning ones.
void require_aligned(const double* p) {
  if (fftw_alignment_of(const_cast<double*>(p)) != 0) {
    throw twcore::NumericalError("PsfConvolver: FFT buffer not SIMD-aligned as its plan");
  }
}

bool smooth7(int n) {
  for (const int p : {2, 3, 5, 7}) {
    while (n % p == 0) n /= p;
  }
  return n == 1;
}

int positive_mod(int a, int n) { return ((a % n) + n) % n; }

}  // namespace

struct PsfConvolver::Impl {
  ConvolverOptions options;
  mutable std::mutex mutex;  // guards the caches below
  std::map<std::tuple<Kind, int, int>, Plan> plans;
  struct Transform {
    PsfKernel kernel;
    Buffer khat;  // Ny x Nx complex spectrum of the (box-summed) kernel
  };
  std::map<std::tuple<int, int, int>, std::vector<std::shared_ptr<const Transform>>> transforms;
  std::map<std::tuple<int, double, double, double>, std::shared_ptr<const PsfKernel>> kernels;
  std::map<std::size_t, std::vector<Buffer>> pool;

  // Caller holds `mutex`.
  fftw_plan plan_locked(Kind kind, int nx, int ny) {
    const auto key = std::make_tuple(kind, nx, ny);
    if (const auto it = plans.find(key); it != plans.end()) return it->second.get();
    const std::size_t n = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);
    // Planning with FFTW_MEASURE overwrites its arrays: plan on scratch ones.
    Buffer a = allocate(2 * n), b = allocate(2 * n);
    const unsigned flags = options.measure ? FFTW_MEASURE : FFTW_ESTIMATE;
    fftw_plan p = nullptr;
    {
      const std::lock_guard<std::mutex> lock(planner_mutex());
      if (options.fft_threads > 1) {
        static std::once_flag once;
        static int threads_ok = 0;
        std::call_once(once, [] { threads_ok = fftw_init_threads(); });
        if (threads_ok != 0) fftw_plan_with_nthreads(options.fft_threads);
      }
      switch (kind) {
        case Kind::forward:
          p = fftw_plan_dft_2d(ny, nx, as_complex(a.get()), as_complex(a.get()), FFTW_FORWARD, flags);
          break;
        case Kind::backward:
          p = fftw_plan_dft_2d(ny, nx, as_complex(a.get()), as_complex(a.get()), FFTW_BACKWARD, flags);
          break;
        case Kind::r2c:
          p = fftw_plan_dft_r2c_2d(ny, nx, a.get(), as_complex(b.get()), flags);
          break;
        case Kind::c2r:
          p = fftw_plan_dft_c2r_2d(ny, nx, as_complex(b.get()), a.get(), flags);
          break;
      }
      if (options.fft_threads > 1) fftw_plan_with_nthreads(1);
    }
    if (p == nullptr) {
      throw twcore::NumericalError("PsfConvolver: FFTW could not plan a " + std::to_string(nx) + "x" +
                                   std::to_string(ny) + " transform");
    }
    return plans.emplace(key, Plan(p)).first->second.get();
  }

  fftw_plan plan(Kind kind, int nx, int ny) {
    const std::lock_guard<std::mutex> lock(mutex);
    return plan_locked(kind, nx, ny);
  }

  // Spectrum of the kernel on an Nx x Ny periodic grid; ratio = 0: the
  // kernel itself, ratio >= 1: the kernel summed over a ratio x ratio box
  // g(q) = sum_{k=0}^{ratio-1} W(q + k) per axis, so that sampling the
  // convolution with g at q = ratio J gives block sums from pixel ratio J on.
  std::shared_ptr<const Transform> transform(const PsfKernel& k, int nx, int ny, int ratio) {
    const std::lock_guard<std::mutex> lock(mutex);
    auto& list = transforms[std::make_tuple(nx, ny, ratio)];
    for (const auto& t : list) {
      if (t->kernel == k) return t;
    }
    const fftw_plan fwd = plan_locked(Kind::forward, nx, ny);
    const std::size_t n = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);
    Buffer khat = allocate(2 * n);
    std::fill(khat.get(), khat.get() + 2 * n, 0.0);
    const int h = k.half_width;
    auto add = [&](int qx, int qy, double value) {
      const std::size_t i = static_cast<std::size_t>(positive_mod(qy, ny)) * static_cast<std::size_t>(nx) +
                            static_cast<std::size_t>(positive_mod(qx, nx));
      khat[2 * i] += value;
    };
    if (ratio == 0) {
      for (int dy = -h; dy <= h; ++dy) {
        for (int dx = -h; dx <= h; ++dx) add(dx, dy, k(dx, dy));
      }
    } else {
      // q runs over [-h - (ratio - 1), h] per axis; separable box sums.
      const int lo = -h - (ratio - 1), len = 2 * h + ratio;
      const int kn = k.size();
      std::vector<double> bx(static_cast<std::size_t>(len) * static_cast<std::size_t>(kn), 0.0);
      for (int dy = -h; dy <= h; ++dy) {
        for (int qx = lo; qx <= h; ++qx) {
          double s = 0.0;
          for (int j = 0; j < ratio; ++j) {
            const int dx = qx + j;
            if (dx >= -h && dx <= h) s += k(dx, dy);
          }
          bx[static_cast<std::size_t>(dy + h) * static_cast<std::size_t>(len) +
             static_cast<std::size_t>(qx - lo)] = s;
        }
      }
      for (int qy = lo; qy <= h; ++qy) {
        for (int qx = lo; qx <= h; ++qx) {
          double s = 0.0;
          for (int j = 0; j < ratio; ++j) {
            const int dy = qy + j;
            if (dy >= -h && dy <= h) {
              s += bx[static_cast<std::size_t>(dy + h) * static_cast<std::size_t>(len) +
                      static_cast<std::size_t>(qx - lo)];
            }
          }
          add(qx, qy, s);
        }
      }
    }
    fftw_execute_dft(fwd, as_complex(khat.get()), as_complex(khat.get()));
    auto t = std::make_shared<Transform>(Transform{k, std::move(khat)});
    list.push_back(t);
    return t;
  }

  // Work buffers, reused (a fresh 10 MB array costs ~1 ms of page faults).
  class Lease {
   public:
    Lease(Impl& impl, std::size_t n) : impl_(impl), n_(n) {
      {
        const std::lock_guard<std::mutex> lock(impl_.mutex);
        auto& free = impl_.pool[n_];
        if (!free.empty()) {
          buf_ = std::move(free.back());
          free.pop_back();
        }
      }
      if (!buf_) buf_ = allocate(n_);
    }
    ~Lease() {
      const std::lock_guard<std::mutex> lock(impl_.mutex);
      impl_.pool[n_].push_back(std::move(buf_));
    }
    Lease(const Lease&) = delete;
    Lease& operator=(const Lease&) = delete;
    double* get() const { return buf_.get(); }

   private:
    Impl& impl_;
    std::size_t n_;
    Buffer buf_;
  };
};

PsfConvolver::PsfConvolver(ConvolverOptions options) : impl_(std::make_unique<Impl>()) {
  if (options.fft_threads < 0) {
    throw twcore::ConfigError("PsfConvolver: fft_threads = " + std::to_string(options.fft_threads) +
                              ": must be >= 0 (0: OpenMP's default)");
  }
  impl_->options = options;
  impl_->options.fft_threads = resolve_threads(options.fft_threads);
}

PsfConvolver::~PsfConvolver() = default;

std::shared_ptr<const PsfKernel> PsfConvolver::kernel(const PsfOptions& psf, double pixel_arcsec) {
  const bool identity = psf_is_identity(psf);
  const auto key =
      std::make_tuple(identity ? 0 : static_cast<int>(psf.type), identity ? 0.0 : psf.fwhm_arcsec,
                      psf.type == PsfType::moffat ? psf.beta : 0.0, pixel_arcsec);
  {
    const std::lock_guard<std::mutex> lock(impl_->mutex);
    if (const auto it = impl_->kernels.find(key); it != impl_->kernels.end()) return it->second;
  }
  auto k = std::make_shared<const PsfKernel>(make_psf_kernel(psf, pixel_arcsec));
  const std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->kernels.emplace(key, std::move(k)).first->second;
}

std::string PsfConvolver::export_wisdom() {
  const std::lock_guard<std::mutex> lock(planner_mutex());
  char* text = fftw_export_wisdom_to_string();
  if (text == nullptr) throw twcore::NumericalError("PsfConvolver: FFTW could not export its wisdom");
  std::string out(text);
  std::free(text);  // allocated with malloc (FFTW manual, "Wisdom Export")
  return out;
}

void PsfConvolver::import_wisdom(const std::string& wisdom) {
  const std::lock_guard<std::mutex> lock(planner_mutex());
  if (fftw_import_wisdom_from_string(wisdom.c_str()) == 0)
    throw twcore::NumericalError("PsfConvolver: FFTW rejected the wisdom text (" +
                                 std::to_string(wisdom.size()) + " bytes): not FFTW wisdom of this build");
}

int PsfConvolver::padded_size(int n, int keep_begin, int keep_len, int h, int multiple) {
  const int need = std::max({n, n - keep_begin + h, keep_begin + keep_len + h, 1});
  for (int m = (need + multiple - 1) / multiple;; ++m) {
    if (smooth7(m) && (multiple * m) % 2 == 0) return multiple * m;
  }
}

namespace {

void check_maps(std::span<const twcore::Image* const> maps, const char* where) {
  for (const auto* m : maps) {
    if (m == nullptr || m->empty() || !m->same_shape(*maps[0])) {
      throw twcore::InputError(std::string(where) + ": maps must be non-empty and of one shape");
    }
  }
}

}  // namespace

void PsfConvolver::convolve(const PsfKernel& k, std::span<twcore::Image* const> maps) {
  if (maps.empty()) return;
  std::vector<const twcore::Image*> cmaps(maps.begin(), maps.end());
  check_maps(cmaps, "PsfConvolver::convolve");
  if (k.size() == 1) {
    for (auto* m : maps) {
      for (double& v : m->values()) v *= k.values[0];
    }
    return;
  }
  const int nx = maps[0]->nx(), ny = maps[0]->ny(), h = k.half_width;
  const int px = padded_size(nx, 0, nx, h, 1), py = padded_size(ny, 0, ny, h, 1);
  const auto t = impl_->transform(k, px, py, 0);
  const double* kh = t->khat.get();
  const std::size_t pxs = static_cast<std::size_t>(px), pn = pxs * static_cast<std::size_t>(py);
  const double scale = 1.0 / static_cast<double>(pn);
  std::size_t m = 0;
  if (maps.size() >= 2) {
    const fftw_plan fwd = impl_->plan(Kind::forward, px, py);
    const fftw_plan bwd = impl_->plan(Kind::backward, px, py);
    Impl::Lease lease(*impl_, 2 * pn);
    double* b = lease.get();
    require_aligned(b);
    for (; m + 1 < maps.size(); m += 2) {
      twcore::Image& ma = *maps[m];
      twcore::Image& mb = *maps[m + 1];
      std::fill(b, b + 2 * pn, 0.0);
      for (int y = 0; y < ny; ++y) {
        double* row = b + 2 * static_cast<std::size_t>(y) * pxs;
        for (int x = 0; x < nx; ++x) {
          row[2 * x] = ma(x, y);
          row[2 * x + 1] = mb(x, y);
        }
      }
      fftw_execute_dft(fwd, as_complex(b), as_complex(b));
      // The spectrum of a real, even kernel is real; the product keeps the
      // real and imaginary maps apart.
      for (std::size_t i = 0; i < pn; ++i) {
        const double re = b[2 * i], im = b[2 * i + 1], kr = kh[2 * i], ki = kh[2 * i + 1];
        b[2 * i] = re * kr - im * ki;
        b[2 * i + 1] = re * ki + im * kr;
      }
      fftw_execute_dft(bwd, as_complex(b), as_complex(b));
      for (int y = 0; y < ny; ++y) {
        const double* row = b + 2 * static_cast<std::size_t>(y) * pxs;
        for (int x = 0; x < nx; ++x) {
          ma(x, y) = row[2 * x] * scale;
          mb(x, y) = row[2 * x + 1] * scale;
        }
      }
    }
  }
  if (m < maps.size()) {
    // One map left: real-to-complex transform of half the size.
    const fftw_plan r2c = impl_->plan(Kind::r2c, px, py);
    const fftw_plan c2r = impl_->plan(Kind::c2r, px, py);
    const std::size_t hx = pxs / 2 + 1;
    Impl::Lease real(*impl_, pn), spec(*impl_, 2 * hx * static_cast<std::size_t>(py));
    double* r = real.get();
    double* c = spec.get();
    require_aligned(r);
    require_aligned(c);
    twcore::Image& ma = *maps[m];
    std::fill(r, r + pn, 0.0);
    for (int y = 0; y < ny; ++y) {
      for (int x = 0; x < nx; ++x)
        r[static_cast<std::size_t>(y) * pxs + static_cast<std::size_t>(x)] = ma(x, y);
    }
    fftw_execute_dft_r2c(r2c, r, as_complex(c));
    for (std::size_t y = 0; y < static_cast<std::size_t>(py); ++y) {
      for (std::size_t x = 0; x < hx; ++x) {
        double* z = c + 2 * (y * hx + x);
        const double* kz = kh + 2 * (y * pxs + x);
        const double re = z[0], im = z[1];
        z[0] = re * kz[0] - im * kz[1];
        z[1] = re * kz[1] + im * kz[0];
      }
    }
    fftw_execute_dft_c2r(c2r, as_complex(c), r);
    for (int y = 0; y < ny; ++y) {
      for (int x = 0; x < nx; ++x)
        ma(x, y) = r[static_cast<std::size_t>(y) * pxs + static_cast<std::size_t>(x)] * scale;
    }
  }
}

std::vector<twcore::Image> PsfConvolver::convolve_rebin(const PsfKernel& k,
                                                        std::span<const twcore::Image* const> maps,
                                                        const BlockWindow& w) {
  std::vector<twcore::Image> out;
  if (maps.empty()) return out;
  check_maps(maps, "PsfConvolver::convolve_rebin");
  const int nx = maps[0]->nx(), ny = maps[0]->ny(), r = w.ratio;
  if (r < 1 || w.nx < 1 || w.ny < 1 || w.x0 < 0 || w.y0 < 0 || w.x0 + r * w.nx > nx || w.y0 + r * w.ny > ny) {
    throw twcore::InputError("PsfConvolver::convolve_rebin: window (ratio " + std::to_string(r) +
                             ", origin " + std::to_string(w.x0) + "," + std::to_string(w.y0) + ", " +
                             std::to_string(w.nx) + "x" + std::to_string(w.ny) +
                             " spaxels) does not lie inside the " + std::to_string(nx) + "x" +
                             std::to_string(ny) + " map");
  }
  if (k.size() == 1) {
    for (const auto* m : maps) {
      out.push_back(rebin_block(*m, r, w.x0, w.y0, w.nx, w.ny));
      for (double& v : out.back().values()) v *= k.values[0];
    }
    return out;
  }
  const int h = k.half_width;
  const int px = padded_size(nx, w.x0, r * w.nx, h, r), py = padded_size(ny, w.y0, r * w.ny, h, r);
  const int mx = px / r, my = py / r;
  const auto t = impl_->transform(k, px, py, r);
  const fftw_plan fwd = impl_->plan(Kind::forward, px, py);
  const fftw_plan bwd = impl_->plan(Kind::backward, mx, my);
  const double* g = t->khat.get();
  const std::size_t pxs = static_cast<std::size_t>(px), pn = pxs * static_cast<std::size_t>(py);
  const std::size_t mxs = static_cast<std::size_t>(mx), mn = mxs * static_cast<std::size_t>(my);
  const double scale = 1.0 / static_cast<double>(pn);
  Impl::Lease big(*impl_, 2 * pn), small(*impl_, 2 * mn);
  double* b = big.get();
  double* s = small.get();
  require_aligned(b);
  require_aligned(s);
  for (std::size_t m = 0; m < maps.size(); m += 2) {
    const twcore::Image& ma = *maps[m];
    const twcore::Image* mb = m + 1 < maps.size() ? maps[m + 1] : nullptr;
    // Pixel (x, y) goes to ((x - x0) mod px, (y - y0) mod py): the window
    // starts at the origin, so spaxel J is sampled at ratio J. px >= nx, so
    // no two pixels share a slot.
    std::fill(b, b + 2 * pn, 0.0);
    for (int y = 0; y < ny; ++y) {
      double* row = b + 2 * static_cast<std::size_t>(positive_mod(y - w.y0, py)) * pxs;
      for (int x = 0; x < nx; ++x) {
        double* z = row + 2 * static_cast<std::size_t>(positive_mod(x - w.x0, px));
        z[0] = ma(x, y);
        z[1] = mb != nullptr ? (*mb)(x, y) : 0.0;
      }
    }
    fftw_execute_dft(fwd, as_complex(b), as_complex(b));
    // Sampling every r-th pixel folds the spectrum: S(k) = sum over the r^2
    // aliases k + (a mx, c my) of B G (the 1/r^2 of the fold and the
    // 1/(mx my) of the small inverse make 1/(px py)).
    std::fill(s, s + 2 * mn, 0.0);
    for (std::size_t ky = 0; ky < static_cast<std::size_t>(py); ++ky) {
      double* srow = s + 2 * (ky % static_cast<std::size_t>(my)) * mxs;
      const double* brow = b + 2 * ky * pxs;
      const double* grow = g + 2 * ky * pxs;
      for (std::size_t a = 0; a < static_cast<std::size_t>(r); ++a) {
        const double* bz = brow + 2 * a * mxs;
        const double* gz = grow + 2 * a * mxs;
        for (std::size_t kx = 0; kx < mxs; ++kx) {
          const double re = bz[2 * kx], im = bz[2 * kx + 1], gr = gz[2 * kx], gi = gz[2 * kx + 1];
          srow[2 * kx] += re * gr - im * gi;
          srow[2 * kx + 1] += re * gi + im * gr;
        }
      }
    }
    fftw_execute_dft(bwd, as_complex(s), as_complex(s));
    twcore::Image oa(w.nx, w.ny), ob(mb != nullptr ? w.nx : 0, mb != nullptr ? w.ny : 0);
    for (int jy = 0; jy < w.ny; ++jy) {
      const double* row = s + 2 * static_cast<std::size_t>(jy) * mxs;
      for (int jx = 0; jx < w.nx; ++jx) {
        oa(jx, jy) = row[2 * jx] * scale;
        if (mb != nullptr) ob(jx, jy) = row[2 * jx + 1] * scale;
      }
    }
    out.push_back(std::move(oa));
    if (mb != nullptr) out.push_back(std::move(ob));
  }
  return out;
}

std::size_t PsfConvolver::n_cached_plans() const {
  const std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->plans.size();
}

std::size_t PsfConvolver::n_cached_transforms() const {
  const std::lock_guard<std::mutex> lock(impl_->mutex);
  std::size_t n = 0;
  for (const auto& [key, list] : impl_->transforms) n += list.size();
  return n;
}

}  // namespace mock
