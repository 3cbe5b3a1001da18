#pragma once
// Thread counts: one convention everywhere a count is given
// (Projector::set_threads, ConvolverOptions::fft_threads,
// pipelines::RunOptions::threads and `twmock run --threads`, the Python
// functions' threads=):
//   0      OpenMP's default (OMP_NUM_THREADS, else every hardware thread);
//   n >= 1 at most n (a stage with less work uses fewer).
// No number depends on it: the deposits are exact integer sums and every
// other reduction runs in a fixed order (tests/pipelines: the same bytes
// with 1 and 2 threads, and under MPI). The one exception is a threaded FFT
// (fft_threads != 1), which FFTW may split differently: equal to rounding,
// so the campaign and the Python package keep fft_threads = 1.
#include <omp.h>

namespace mock {

// The threads a count stands for (0: OpenMP's default).
inline int resolve_threads(int threads) { return threads > 0 ? threads : omp_get_max_threads(); }

// Sets OpenMP's default for the calling thread's later parallel regions
// while it lives (0: leaves it as it is), and restores the previous one.
class ScopedThreads {
 public:
  explicit ScopedThreads(int threads) : previous_(omp_get_max_threads()), set_(threads > 0) {
    if (set_) omp_set_num_threads(threads);
  }
  ~ScopedThreads() {
    if (set_) omp_set_num_threads(previous_);
  }
  ScopedThreads(const ScopedThreads&) = delete;
  ScopedThreads& operator=(const ScopedThreads&) = delete;

 private:
  int previous_;
  bool set_;
};

}  // namespace mock
