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
  // Grouped deposit (project_groups): particle i goes to group group[i],
  // whose maps are interleaved per cell (cell-major, then group) and whose
  // fixed-point scales are scales[3 g .. 3 g + 2].
  const std::uint8_t* group = nullptr;
  std::size_t n_groups = 1;
  const double* scales = nullptr;
};

// Deposits particles [begin, end); returns the number dropped (also counted
// per group in dropped_per_group[] when Grouped).
template <bool Cic, bool V2, bool Grouped = false>
long long deposit_range(const ParticleSet& p, std::size_t begin, std::size_t end, const Deposit& d,
                        std::int64_t* grid, long long* dropped_per_group = nullptr) {
  constexpr std::size_t per = V2 ? 3 : 2;
  // Integers per cell: one (Sigma, V Sigma[, V^2 Sigma]) per group.
  const std::size_t stride = Grouped ? per * d.n_groups : per;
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
  std::size_t offset[block];  // of the particle's first integer in the grid
  double q[block][3];
  double fx[block], fy[block];
  for (std::size_t b = begin; b < end; b += block) {
    const std::size_t nb = std::min(block, end - b);
    for (std::size_t k = 0; k < nb; ++k) {
      const std::size_t i = b + k;
      double u, w, v;
      d.t.apply(px[i], py[i], pz[i], pvx[i], pvy[i], pvz[i], u, w, v);
      const double m = pm[i];
      std::size_t gk = 0;
      if constexpr (Grouped) {
        gk = d.group[i];
        const double* sc = d.scales + 3 * gk;
        q[k][0] = m * sc[0];
        q[k][1] = m * v * sc[1];
        q[k][2] = m * v * v * sc[2];
      } else {
        q[k][0] = m * d.s_m;
        q[k][1] = m * v * d.s_v;
        q[k][2] = m * v * v * d.s_v2;
      }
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
      if constexpr (Grouped) dropped_per_group[gk] += ok ? 0 : 1;
      const std::size_t cell = ok ? static_cast<std::size_t>(iy) * n + static_cast<std::size_t>(ix) : d.trash;
      offset[k] = stride * cell + per * gk;
      __builtin_prefetch(grid + offset[k], 1);
      if constexpr (Cic) __builtin_prefetch(grid + offset[k] + stride * n, 1);
    }
    for (std::size_t k = 0; k < nb; ++k) {
      std::int64_t* g00 = grid + offset[k];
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
        for (std::size_t c = 0; c < per; ++c) {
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

using RangeFn = long long (*)(const ParticleSet&, std::size_t, std::size_t, const Deposit&, std::int64_t*,
                              long long*);

template <bool Grouped>
RangeFn select_range(DepositScheme scheme, bool with_v2) {
  if (scheme == DepositScheme::cic)
    return with_v2 ? deposit_range<true, true, Grouped> : deposit_range<true, false, Grouped>;
  return with_v2 ? deposit_range<false, true, Grouped> : deposit_range<false, false, Grouped>;
}

// The fixed-point scales of a set of np particles whose largest |mass| and
// |velocity component| are max_m and max_v: |V_los| <= |v| <= sqrt(3) max
// |component|; 1.001 covers rounding.
void set_scales(std::size_t np, float max_m, float max_v, double& s_m, double& s_v, double& s_v2) {
  if (!std::isfinite(max_m) || !std::isfinite(max_v)) {
    throw twcore::InputError("particle set: non-finite mass or velocity: validate the snapshot first");
  }
  const double sum_m = static_cast<double>(np) * max_m * 1.001;
  const double vbound = std::sqrt(3.0) * max_v * 1.001;
  s_m = fixed_scale(sum_m);
  s_v = fixed_scale(sum_m * vbound);
  s_v2 = fixed_scale(sum_m * vbound * vbound);
}

// Deposit threads: fewer with fewer particles (one per 1e5).
int deposit_threads(int requested, std::size_t np) {
  const int nt = std::min(std::max(1, resolve_threads(requested)), max_deposit_threads);
  return static_cast<int>(
      std::min<std::size_t>(static_cast<std::size_t>(nt), std::max<std::size_t>(1, np / 100000)));
}

void size_maps(FineMaps& out, const FineGrid& grid, bool with_v2) {
  const int n = grid.n_fine();
  out.grid = grid;
  for (auto* img : {&out.sigma, &out.vsigma}) {
    if (img->nx() != n || img->ny() != n) *img = twcore::Image(n, n);
  }
  if (with_v2) {
    if (!out.v2sigma || out.v2sigma->nx() != n || out.v2sigma->ny() != n) out.v2sigma = twcore::Image(n, n);
  } else {
    out.v2sigma.reset();
  }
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
  Deposit d{detail::ViewTransform(view, grid), n, 0, 0.0, 0.0, 0.0};
  d.trash = static_cast<std::size_t>(n) * static_cast<std::size_t>(n);
  set_scales(np, max_m, max_v, d.s_m, d.s_v, d.s_v2);

  const int stride = with_v2 ? 3 : 2;
  const std::size_t cells = d.trash + static_cast<std::size_t>(n) + 2;  // + scratch for dropped particles
  const std::size_t len = cells * static_cast<std::size_t>(stride);
  const int nt = deposit_threads(threads_, np);
  if (grids_.size() < static_cast<std::size_t>(nt)) grids_.resize(static_cast<std::size_t>(nt));
  for (int t = 0; t < nt; ++t) {
    auto& g = grids_[static_cast<std::size_t>(t)];
    if (g.size() != len) g.assign(len, 0);  // grids are left zeroed by the previous call
  }

  const RangeFn fn = select_range<false>(scheme, with_v2);
  long long dropped = 0;
  if (nt == 1) {
    dropped = fn(particles, 0, np, d, grids_[0].data(), nullptr);
  } else {
#pragma omp parallel num_threads(nt) reduction(+ : dropped)
    {
      const auto t = static_cast<std::size_t>(omp_get_thread_num());
      const auto tn = static_cast<std::size_t>(omp_get_num_threads());
      dropped += fn(particles, np * t / tn, np * (t + 1) / tn, d, grids_[t].data(), nullptr);
    }
  }

  // Reduce in thread order (integers: exact whatever the order), convert to
  // double, and leave every grid zeroed for the next view.
  size_maps(out, grid, with_v2);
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

GroupCounts count_groups(const ParticleSet& particles, std::span<const std::uint8_t> group, int n_groups) {
  check_sizes(particles);
  const std::size_t np = particles.size();
  if (group.size() != np)
    throw twcore::InputError("grouped deposit: " + std::to_string(group.size()) + " group numbers for " +
                             std::to_string(np) + " particles");
  if (n_groups < 1 || n_groups > 256)
    throw twcore::ConfigError("grouped deposit: " + std::to_string(n_groups) + " groups (expected 1-256)");
  const auto ng = static_cast<std::size_t>(n_groups);
  GroupCounts c;
  c.n_groups = n_groups;
  c.count.assign(ng, 0);
  c.max_m.assign(ng, 0.0f);
  c.max_v.assign(ng, 0.0f);
  const float *pm = particles.mass.data(), *pvx = particles.vx.data(), *pvy = particles.vy.data(),
              *pvz = particles.vz.data();
  for (std::size_t i = 0; i < np; ++i) {
    const std::size_t g = group[i];
    if (g >= ng)
      throw twcore::InputError("grouped deposit: particle " + std::to_string(i) + " is in group " +
                               std::to_string(g) + " of " + std::to_string(n_groups));
    const float a = std::fabs(pvx[i]), b = std::fabs(pvy[i]), cz = std::fabs(pvz[i]), m = std::fabs(pm[i]);
    const float ab = a > b ? a : b;
    const float abc = ab > cz ? ab : cz;
    ++c.count[g];
    c.max_v[g] = c.max_v[g] > abc ? c.max_v[g] : abc;
    c.max_m[g] = c.max_m[g] > m ? c.max_m[g] : m;
  }
  return c;
}

void Projector::project_groups(const ParticleSet& particles, std::span<const std::uint8_t> group,
                               int n_groups, const ViewParams& view, const FineGrid& grid,
                               DepositScheme scheme, bool with_v2, std::vector<FineMaps>& out) {
  project_groups(particles, group, count_groups(particles, group, n_groups), view, grid, scheme, with_v2,
                 out);
}

void Projector::project_groups(const ParticleSet& particles, std::span<const std::uint8_t> group,
                               const GroupCounts& counts, const ViewParams& view, const FineGrid& grid,
                               DepositScheme scheme, bool with_v2, std::vector<FineMaps>& out) {
  check_sizes(particles);
  const std::size_t np = particles.size();
  const int n = grid.n_fine();
  const auto ng = static_cast<std::size_t>(counts.n_groups);
  if (group.size() != np || counts.count.size() != ng || ng < 1)
    throw twcore::InputError("grouped deposit: group counts made for other particles (" +
                             std::to_string(group.size()) + " group numbers, " + std::to_string(np) +
                             " particles)");
  if (scheme == DepositScheme::cic && n < 2)
    throw twcore::ConfigError("CIC deposit needs a fine grid of >= 2 pixels");
  const std::vector<std::size_t>& count = counts.count;
  // Each group's scales: the same as project() of the group's particles
  // alone (maxima are exact, sums are integers).
  std::vector<double> scales(3 * ng);
  for (std::size_t g = 0; g < ng; ++g)
    set_scales(count[g], counts.max_m[g], counts.max_v[g], scales[3 * g], scales[3 * g + 1],
               scales[3 * g + 2]);

  Deposit d{detail::ViewTransform(view, grid), n, 0, 0.0, 0.0, 0.0};
  d.trash = static_cast<std::size_t>(n) * static_cast<std::size_t>(n);
  d.group = group.data();
  d.n_groups = ng;
  d.scales = scales.data();

  const std::size_t per = with_v2 ? 3 : 2;
  const std::size_t stride = per * ng;
  const std::size_t len = (d.trash + static_cast<std::size_t>(n) + 2) * stride;
  const int nt = deposit_threads(threads_, np);
  if (group_grids_.size() < static_cast<std::size_t>(nt)) group_grids_.resize(static_cast<std::size_t>(nt));
  for (int t = 0; t < nt; ++t) {
    auto& g = group_grids_[static_cast<std::size_t>(t)];
    if (g.size() != len) g.assign(len, 0);  // left zeroed by the previous call
  }
  std::vector<long long> dropped(ng * static_cast<std::size_t>(nt), 0);
  const RangeFn fn = select_range<true>(scheme, with_v2);
  if (nt == 1) {
    fn(particles, 0, np, d, group_grids_[0].data(), dropped.data());
  } else {
#pragma omp parallel num_threads(nt)
    {
      const auto t = static_cast<std::size_t>(omp_get_thread_num());
      const auto tn = static_cast<std::size_t>(omp_get_num_threads());
      fn(particles, np * t / tn, np * (t + 1) / tn, d, group_grids_[t].data(), dropped.data() + t * ng);
    }
  }

  // As project(): reduce the threads' grids, convert each group with its
  // own scales, leave the grids zeroed.
  if (out.size() != ng) out.resize(ng);
  std::vector<double*> os(ng), ov(ng), ov2(ng, nullptr);
  for (std::size_t g = 0; g < ng; ++g) {
    size_maps(out[g], grid, with_v2);
    os[g] = out[g].sigma.data();
    ov[g] = out[g].vsigma.data();
    if (with_v2) ov2[g] = out[g].v2sigma->data();
    long long dr = 0;
    for (int t = 0; t < nt; ++t) dr += dropped[static_cast<std::size_t>(t) * ng + g];
    out[g].n_dropped = dr;
    out[g].n_deposited = static_cast<long long>(count[g]) - dr;
  }
  std::vector<double> inverse(3 * ng);
  for (std::size_t k = 0; k < 3 * ng; ++k) inverse[k] = 1.0 / scales[k];
  // Thread grids added into the first (integers: exact in any order), then
  // one pass converting every group of a cell, then one memset per grid.
  std::int64_t* g0 = group_grids_[0].data();
  const std::size_t n_int = d.trash * stride;
  for (int t = 1; t < nt; ++t) {
    const std::int64_t* gt = group_grids_[static_cast<std::size_t>(t)].data();
#pragma omp parallel for schedule(static) num_threads(nt)
    for (std::ptrdiff_t k = 0; k < static_cast<std::ptrdiff_t>(n_int); ++k) g0[k] += gt[k];
  }
  const auto npix = static_cast<std::ptrdiff_t>(d.trash);
  const double* inv = inverse.data();
#pragma omp parallel for schedule(static) num_threads(nt)
  for (std::ptrdiff_t i = 0; i < npix; ++i) {
    const std::int64_t* cell = g0 + static_cast<std::size_t>(i) * stride;
    for (std::size_t g = 0; g < ng; ++g) {
      os[g][i] = static_cast<double>(cell[per * g]) * inv[3 * g];
      ov[g][i] = static_cast<double>(cell[per * g + 1]) * inv[3 * g + 1];
      if (with_v2) ov2[g][i] = static_cast<double>(cell[per * g + 2]) * inv[3 * g + 2];
    }
  }
  for (int t = 0; t < nt; ++t) {
    auto& g = group_grids_[static_cast<std::size_t>(t)];
    std::fill(g.begin(), g.end(), 0);
  }
}

FineMaps Projector::project(const ParticleSet& particles, const ViewParams& view, const FineGrid& grid,
                            DepositScheme scheme, bool with_v2) {
  FineMaps out;
  project(particles, view, grid, scheme, with_v2, out);
  return out;
}

}  // namespace mock
