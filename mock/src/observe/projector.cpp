// Projection + deposit of particles on the fine grid (projector.hpp).
// Exact, order-independent sums: every particle's contribution is rounded
// once to a 64-bit fixed-point integer (scale 2^k chosen from the largest
// |mass| and |velocity| so that no sum can overflow; resolution ~2^-61 of the
// largest possible total) and integers are added, so the maps are
// bit-identical for any number of OpenMP threads and Sigma is conserved
// exactly (CIC: the fourth weight takes the remainder). Threads use
// per-thread grids (only when threaded) reduced in thread order.
#include "mock/projector.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>

#include "mock/threads.hpp"
#include "twcore/error.hpp"
#include "view_transform.hpp"

namespace mock {
namespace {

// Each deposit thread holds a grid of its own (~10 MB at 1000^2 pixels):
// more than this many would cost more memory than they save time.
constexpr int max_deposit_threads = 16;

// Largest power of two 2^k with bound * 2^k < 2^61: sums of |values| <= bound
// then stay 4x below the int64 range.
double fixed_scale(double bound) {
  if (!(bound > 0.0)) return 1.0;
  int e = 0;
  std::frexp(bound, &e);  // bound < 2^e
  return std::ldexp(1.0, 61 - e);
}

// Round half away from zero: the same integer for a particle whatever the
// thread, the chunk or the vector lane that handles it.
// copysign, not a comparison: the sign of V_los is random, a branch would
// be mispredicted half the time.
inline std::int64_t to_fixed(double x) { return static_cast<std::int64_t>(x + std::copysign(0.5, x)); }

struct Deposit {
  detail::ViewTransform t;
  long n;
  std::size_t trash;  // first cell of the scratch area that takes dropped particles
  double s_m, s_v, s_v2;
};

template <bool Cic, bool V2>
long long deposit_range(const ParticleSet& p, std::size_t begin, std::size_t end, const Deposit& d,
                        std::int64_t* grid) {
  constexpr std::size_t stride = V2 ? 3 : 2;
  // Blocks of particles: first project the block and prefetch its grid
  // cells, then add; the cache misses of a block then overlap instead of
  // stalling one particle after the other (3x faster on a 745^2 grid;
  // 256 is the best block size measured, between 64 and 1024).
  constexpr std::size_t block = 256;
  const float* px = p.x.data();
  const float* py = p.y.data();
  const float* pz = p.z.data();
  const float* pvx = p.vx.data();
  const float* pvy = p.vy.data();
  const float* pvz = p.vz.data();
  const float* pm = p.mass.data();
  const auto n = static_cast<unsigned long>(d.n);
  long long dropped = 0;
  std::size_t cell[block];
  double q[block][3];
  double fx[block], fy[block];
  for (std::size_t b = begin; b < end; b += block) {
    const std::size_t nb = std::min(block, end - b);
    for (std::size_t k = 0; k < nb; ++k) {
      const std::size_t i = b + k;
      double u, w, v;
      d.t.apply(px[i], py[i], pz[i], pvx[i], pvy[i], pvz[i], u, w, v);
      const double m = pm[i];
      q[k][0] = m * d.s_m;
      q[k][1] = m * v * d.s_v;
      q[k][2] = m * v * v * d.s_v2;
      bool ok;
      long ix, iy;
      if constexpr (!Cic) {
        // Nearest grid point: floor(u + 0.5), with u + 2.5 > 0 so truncation is floor.
        ix = static_cast<long>(u + 2.5) - 2;
        iy = static_cast<long>(w + 2.5) - 2;
        ok = static_cast<unsigned long>(ix) < n && static_cast<unsigned long>(iy) < n;
      } else {
        // Cloud in cell: a square of one fine pixel centred on the particle,
        // shared among the four cells whose centres surround it.
        ix = static_cast<long>(u + 2.0) - 2;
        iy = static_cast<long>(w + 2.0) - 2;
        fx[k] = u - static_cast<double>(ix);
        fy[k] = w - static_cast<double>(iy);
        ok = static_cast<unsigned long>(ix) < n - 1 && static_cast<unsigned long>(iy) < n - 1;
      }
      dropped += ok ? 0 : 1;
      cell[k] = ok ? static_cast<std::size_t>(iy) * n + static_cast<std::size_t>(ix) : d.trash;
      __builtin_prefetch(grid + stride * cell[k], 1);
      if constexpr (Cic) __builtin_prefetch(grid + stride * (cell[k] + n), 1);
    }
    for (std::size_t k = 0; k < nb; ++k) {
      std::int64_t* g00 = grid + stride * cell[k];
      if constexpr (!Cic) {
        g00[0] += to_fixed(q[k][0]);
        g00[1] += to_fixed(q[k][1]);
        if constexpr (V2) g00[2] += to_fixed(q[k][2]);
      } else {
        const double w00 = (1.0 - fx[k]) * (1.0 - fy[k]), w10 = fx[k] * (1.0 - fy[k]),
                     w01 = (1.0 - fx[k]) * fy[k];
        std::int64_t* g10 = g00 + stride;
        std::int64_t* g01 = g00 + stride * n;
        std::int64_t* g11 = g01 + stride;
        for (std::size_t c = 0; c < (V2 ? 3 : 2); ++c) {
          const double qc = q[k][c];
          const std::int64_t total = to_fixed(qc);
          const std::int64_t q00 = to_fixed(qc * w00), q10 = to_fixed(qc * w10), q01 = to_fixed(qc * w01);
          g00[c] += q00;
          g10[c] += q10;
          g01[c] += q01;
          g11[c] += total - q00 - q10 - q01;  // the remainder: the four add up to the particle exactly
        }
      }
    }
  }
  return dropped;
}

using RangeFn = long long (*)(const ParticleSet&, std::size_t, std::size_t, const Deposit&, std::int64_t*);

RangeFn select_range(DepositScheme scheme, bool with_v2) {
  if (scheme == DepositScheme::cic) return with_v2 ? deposit_range<true, true> : deposit_range<true, false>;
  return with_v2 ? deposit_range<false, true> : deposit_range<false, false>;
}

void check_sizes(const ParticleSet& p) {
  const std::size_t n = p.x.size();
  if (p.y.size() != n || p.z.size() != n || p.vx.size() != n || p.vy.size() != n || p.vz.size() != n ||
      p.mass.size() != n) {
    throw twcore::InputError("particle set: arrays of different lengths (x has " + std::to_string(n) +
                             ", mass has " + std::to_string(p.mass.size()) +
                             "): every array must have one value per particle");
  }
}

}  // namespace

void Projector::project(const ParticleSet& particles, const ViewParams& view, const FineGrid& grid,
                        DepositScheme scheme, bool with_v2, FineMaps& out) {
  check_sizes(particles);
  const std::size_t np = particles.size();
  const int n = grid.n_fine();
  if (scheme == DepositScheme::cic && n < 2)
    throw twcore::ConfigError("CIC deposit needs a fine grid of >= 2 pixels");

  // Bounds for the fixed-point scales: maxima are exact, so the scales do
  // not depend on the thread count.
  float max_m = 0.0f, max_v = 0.0f;
  const float *pm = particles.mass.data(), *pvx = particles.vx.data(), *pvy = particles.vy.data(),
              *pvz = particles.vz.data();
#pragma omp parallel for reduction(max : max_m, max_v) schedule(static)
  for (std::size_t i = 0; i < np; ++i) {
    // Written as selects so that the loop vectorises (maxps).
    const float a = std::fabs(pvx[i]), b = std::fabs(pvy[i]), c = std::fabs(pvz[i]), m = std::fabs(pm[i]);
    const float ab = a > b ? a : b;
    const float abc = ab > c ? ab : c;
    max_v = max_v > abc ? max_v : abc;
    max_m = max_m > m ? max_m : m;
  }
  if (!std::isfinite(max_m) || !std::isfinite(max_v)) {
    throw twcore::InputError("particle set: non-finite mass or velocity: validate the snapshot first");
  }
  // |V_los| <= |v| <= sqrt(3) max |component|; 1.001 covers rounding.
  const double sum_m = static_cast<double>(np) * max_m * 1.001;
  const double vbound = std::sqrt(3.0) * max_v * 1.001;

  Deposit d{detail::ViewTransform(view, grid), n, 0, 0.0, 0.0, 0.0};
  d.trash = static_cast<std::size_t>(n) * static_cast<std::size_t>(n);
  d.s_m = fixed_scale(sum_m);
  d.s_v = fixed_scale(sum_m * vbound);
  d.s_v2 = fixed_scale(sum_m * vbound * vbound);

  const int stride = with_v2 ? 3 : 2;
  const std::size_t cells = d.trash + static_cast<std::size_t>(n) + 2;  // + scratch for dropped particles
  const std::size_t len = cells * static_cast<std::size_t>(stride);
  int nt = std::min(std::max(1, resolve_threads(threads_)), max_deposit_threads);
  nt = static_cast<int>(
      std::min<std::size_t>(static_cast<std::size_t>(nt), std::max<std::size_t>(1, np / 100000)));
  if (grids_.size() < static_cast<std::size_t>(nt)) grids_.resize(static_cast<std::size_t>(nt));
  for (int t = 0; t < nt; ++t) {
    auto& g = grids_[static_cast<std::size_t>(t)];
    if (g.size() != len) g.assign(len, 0);  // grids are left zeroed by the previous call
  }

  const RangeFn fn = select_range(scheme, with_v2);
  long long dropped = 0;
  if (nt == 1) {
    dropped = fn(particles, 0, np, d, grids_[0].data());
  } else {
#pragma omp parallel num_threads(nt) reduction(+ : dropped)
    {
      const auto t = static_cast<std::size_t>(omp_get_thread_num());
      const auto tn = static_cast<std::size_t>(omp_get_num_threads());
      dropped += fn(particles, np * t / tn, np * (t + 1) / tn, d, grids_[t].data());
    }
  }

  // Reduce in thread order (integers: exact whatever the order), convert to
  // double, and leave every grid zeroed for the next view.
  out.grid = grid;
  for (auto* img : {&out.sigma, &out.vsigma}) {
    if (img->nx() != n || img->ny() != n) *img = twcore::Image(n, n);
  }
  if (with_v2) {
    if (!out.v2sigma || out.v2sigma->nx() != n || out.v2sigma->ny() != n) out.v2sigma = twcore::Image(n, n);
  } else {
    out.v2sigma.reset();
  }
  double* os = out.sigma.data();
  double* ov = out.vsigma.data();
  double* ov2 = with_v2 ? out.v2sigma->data() : nullptr;
  const double inv_m = 1.0 / d.s_m, inv_v = 1.0 / d.s_v, inv_v2 = 1.0 / d.s_v2;
  const auto npix = static_cast<std::ptrdiff_t>(d.trash);
  const auto st = static_cast<std::size_t>(stride);
#pragma omp parallel for schedule(static) num_threads(nt)
  for (std::ptrdiff_t i = 0; i < npix; ++i) {
    const auto c = static_cast<std::size_t>(i) * st;
    std::int64_t s[3] = {0, 0, 0};
    for (int t = 0; t < nt; ++t) {
      std::int64_t* g = grids_[static_cast<std::size_t>(t)].data() + c;
      for (std::size_t k = 0; k < st; ++k) {
        s[k] += g[k];
        g[k] = 0;
      }
    }
    os[i] = static_cast<double>(s[0]) * inv_m;
    ov[i] = static_cast<double>(s[1]) * inv_v;
    if (ov2 != nullptr) ov2[i] = static_cast<double>(s[2]) * inv_v2;
  }
  for (int t = 0; t < nt; ++t) {
    auto& g = grids_[static_cast<std::size_t>(t)];
    std::fill(g.begin() + static_cast<std::ptrdiff_t>(d.trash * st), g.end(), 0);
  }
  out.n_dropped = dropped;
  out.n_deposited = static_cast<long long>(np) - dropped;
}

FineMaps Projector::project(const ParticleSet& particles, const ViewParams& view, const FineGrid& grid,
                            DepositScheme scheme, bool with_v2) {
  FineMaps out;
  project(particles, view, grid, scheme, with_v2, out);
  return out;
}

}  // namespace mock
