// The radial TW method (radial_tw.hpp; docs/TW_METHOD.md, "Radial TW").
// Eigen does the dense algebra: the SVD of the slit-by-bin matrix (rank and
// the resolution of the unregularised system) and complete orthogonal
// decompositions of the regularised, stacked system [M; lambda L].
// Single-threaded on purpose (EIGEN_DONT_PARALLELIZE): a view's numbers must
// not depend on the number of threads (docs/ARCHITECTURE.md).
#define EIGEN_DONT_PARALLELIZE
#include "twcore/radial_tw.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "twcore/maps.hpp"
#include "twcore/slits.hpp"
#include "twcore/units.hpp"

namespace twcore {

void RadialTwOptions::validate(const std::string& path) const {
  if (!bins_kpc.empty()) {
    check_option(bins_kpc.size() >= 2, path, "bins_kpc", bins_kpc.size(),
                 "edges given: need at least two (one bin), or none for n_bins equal bins");
    for (std::size_t j = 0; j < bins_kpc.size(); ++j) {
      check_bounds(bin_edge_bounds, path, "bins_kpc", bins_kpc[j], "(kpc, in the disk plane)");
      if (j > 0)
        check_option(bins_kpc[j] > bins_kpc[j - 1], path, "bins_kpc",
                     format_option_value(bins_kpc[j]) + " after " + format_option_value(bins_kpc[j - 1]),
                     "edges must be strictly increasing");
    }
  }
  check_bounds(n_bins_bounds, path, "n_bins", n_bins);
  if (lambda) check_bounds(lambda_bounds, path, "lambda", *lambda, "(unset = generalised cross-validation)");
  check_bounds(min_resolution_bounds, path, "min_resolution", min_resolution);
}

const std::vector<std::string>& radial_tw_columns() {
  static const std::vector<std::string> cols = {"method",
                                                "r_in_kpc",
                                                "r_out_kpc",
                                                "omega_p",
                                                "omega_err",
                                                "omega_err_method",
                                                "status",
                                                "reason",
                                                "regularisation",
                                                "lambda",
                                                "lambda_rule",
                                                "resolution",
                                                "n_slits",
                                                "light",
                                                "omega_err_least_squares",
                                                "omega_err_particle_jackknife",
                                                "omega_err_particle_bootstrap",
                                                "omega_err_monte_carlo",
                                                "effective_dof",
                                                "rms_residual_kms",
                                                "rank",
                                                "n_equations"};
  return cols;
}

CsvTable radial_tw_table(const RadialTwResult& r) {
  CsvTable t(radial_tw_columns());
  const std::string reg = to_string(r.regularisation);
  const auto whole = [&](const RadialBin* b) -> std::vector<CsvValue> {
    const auto opt = [&](std::optional<double> RadialBin::*m) -> CsvValue {
      return b ? CsvValue(b->*m) : CsvValue(std::optional<double>());
    };
    // A bin's own reason; the whole result's (no usable slit) on its one row.
    const std::string reason = b ? b->reason : r.reason;
    return {"twr",
            b ? CsvValue(b->r_in_kpc) : CsvValue(std::optional<double>()),
            b ? CsvValue(b->r_out_kpc) : CsvValue(std::optional<double>()),
            opt(&RadialBin::omega_p),
            opt(&RadialBin::omega_err),
            b && b->omega_err ? b->omega_err_method : "",
            to_string(b ? b->status : r.status),
            reason,
            reg,
            r.lambda,
            r.lambda_rule,
            opt(&RadialBin::resolution),
            b ? b->n_slits : 0,
            b ? CsvValue(b->light) : CsvValue(std::optional<double>()),
            opt(&RadialBin::omega_err_least_squares),
            opt(&RadialBin::omega_err_particle_jackknife),
            opt(&RadialBin::omega_err_particle_bootstrap),
            opt(&RadialBin::omega_err_monte_carlo),
            r.effective_dof,
            r.rms_residual_kms,
            r.rank,
            r.n_slits};
  };
  if (r.bins.empty()) t.add_row(whole(nullptr));
  for (const RadialBin& b : r.bins) t.add_row(whole(&b));
  return t;
}

namespace detail {
namespace {

std::string fmt4(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.4g", v);
  return buf;
}

using Mat = Eigen::MatrixXd;
using Vec = Eigen::VectorXd;

// The penalty operator: identity or the p-th differences of adjacent bins.
Mat penalty_matrix(RadialRegularisation kind, int n) {
  if (kind == RadialRegularisation::tikhonov) return Mat::Identity(n, n);
  const int order = kind == RadialRegularisation::constant ? 1 : kind == RadialRegularisation::linear ? 2 : 3;
  Mat l = Mat::Identity(n, n);
  for (int p = 0; p < order && l.rows() > 1; ++p) {
    Mat d(l.rows() - 1, n);
    for (int r = 0; r + 1 < l.rows(); ++r) d.row(r) = l.row(r + 1) - l.row(r);
    l = d;
  }
  return l;
}

// The regularised solution at lambda: Omega = P d with P the pseudo-inverse
// of [M; lambda L] restricted to the data rows.
struct Solve {
  Mat p;  // n x m
  Vec omega;
  double trace_hat = 0.0;
  double rss = 0.0;
};

Solve solve_at(const Mat& m, const Vec& d, const Mat& l, double lambda) {
  Solve s;
  // The normal equations (M^T M + lambda^2 L^T L) P = M^T, by LDLT: the
  // penalty makes them well conditioned, and at 5-10 bins they cost a fifth
  // of a decomposition of the stacked [M; lambda L] (GCV solves 91 times).
  // Where the stacked system is rank-deficient (a null direction of M that
  // the penalty does not see) the LDLT is not positive definite: then the
  // minimum-norm solution from the complete orthogonal decomposition.
  const Mat a = m.transpose() * m + (lambda * lambda) * (l.transpose() * l);
  const Eigen::LDLT<Mat> ldlt(a);
  const Vec dg = ldlt.vectorD();
  const double dmax = dg.size() > 0 ? dg.cwiseAbs().maxCoeff() : 0.0;
  if (ldlt.info() == Eigen::Success && dg.size() > 0 && dg.minCoeff() > 1.0e-12 * dmax) {
    s.p = ldlt.solve(m.transpose());
  } else {
    Mat stacked(m.rows() + l.rows(), m.cols());
    stacked << m, lambda * l;
    Eigen::CompleteOrthogonalDecomposition<Mat> cod(stacked);
    s.p = cod.pseudoInverse().leftCols(m.rows());
  }
  s.omega = s.p * d;
  s.trace_hat = (m * s.p).trace();
  s.rss = (d - m * s.omega).squaredNorm();
  return s;
}

}  // namespace

RadialTwResult radial_tw(const MapSet& maps, std::span<const Slit> slits, std::span<const SlitSums> sums,
                         std::span<const char> usable, double xc_kpc, double vsys_kms, double incl_deg,
                         const RadialTwOptions& options) {
  RadialTwResult res;
  res.regularisation = options.regularisation;
  const double incl = units::deg_to_rad(incl_deg);
  const double sin_i = std::sin(incl), cos_i = std::cos(incl);

  // Rows: the usable slits (defined sums, positive flux).
  std::vector<std::size_t> rows;
  for (std::size_t k = 0; k < slits.size(); ++k)
    if (usable[k] && sums[k].sigma > 0.0 && sums[k].n_cells > 0) rows.push_back(k);

  // Edges: the user's, or n_bins equal bins out to the longest half-length
  // of the laid slits (geometry, not light: a resampled replica with an
  // empty outer slit then has the same bins as the measurement).
  double l_max = 0.0;
  for (const Slit& sl : slits)
    if (!sl.cells.empty()) l_max = std::max(l_max, sl.half_length_kpc);
  res.edges_kpc = options.bins_kpc;
  if (res.edges_kpc.empty() && l_max > 0.0) {
    for (int j = 0; j <= options.n_bins; ++j) res.edges_kpc.push_back(l_max * j / options.n_bins);
  }
  const auto& e = res.edges_kpc;
  if (e.size() < 2) {
    res.reason = "no usable slit";
    return res;
  }
  auto undefined_all = [&](const std::string& why) {
    for (auto& b : res.bins) degrade(b.status, b.reason, TwStatus::undefined, why);
    res.status = TwStatus::undefined;
    res.reason = why;
    return res;
  };

  // One pass over the cells: the deprojected radius of each (thin disk,
  // about the adopted centre), compared squared with the squared edges, and
  // its light and X-weighted light added to its bin. Columns: [0, e_0) (light
  // inside the first edge), the given bins, [e_last, reach) (beyond the last
  // edge); the two outer columns are kept only if they hold cells.
  // (Edge-on: radii unused, every bin undefined below.)
  const double inv_cos = cos_i > 1.0e-6 ? 1.0 / cos_i : 0.0;
  const int n_given = static_cast<int>(e.size()) - 1;
  const int n_cols = n_given + 2;
  std::vector<double> e2(e.size());
  for (std::size_t j = 0; j < e.size(); ++j) e2[j] = e[j] * e[j];
  const int m = static_cast<int>(rows.size());
  Mat kx = Mat::Zero(m, n_cols);  // sum w F (X - Xc) per row and column
  std::vector<double> light(static_cast<std::size_t>(n_cols), 0.0);
  std::vector<int> n_seen(static_cast<std::size_t>(n_cols), 0);
  std::vector<char> seen(static_cast<std::size_t>(n_cols));
  std::vector<double> acc(static_cast<std::size_t>(n_cols));
  bool any_inside = false, any_beyond = false;
  double r2_reach = 0.0;
  const double* f = maps.flux.data();
  for (int r = 0; r < m; ++r) {
    std::fill(acc.begin(), acc.end(), 0.0);
    std::fill(seen.begin(), seen.end(), 0);
    // A slit's cells run along X, so their column changes a few times per
    // slit: the sums of a run of cells in one column are kept locally and
    // added to that column when the run ends (one store per run, not per
    // cell; this pass is most of TWR's cost, docs/PERFORMANCE.md).
    int run_col = -1;
    double run_acc = 0.0, run_light = 0.0;
    bool run_seen = false;
    const auto flush = [&] {
      if (run_col < 0) return;
      const auto k = static_cast<std::size_t>(run_col);
      acc[k] += run_acc;
      light[k] += run_light;
      if (run_seen) seen[k] = 1;
    };
    for (const SlitCell& c : slits[rows[static_cast<std::size_t>(r)]].cells) {
      const double dx = c.x_kpc - xc_kpc, dy = c.y_kpc * inv_cos;
      const double r2 = dx * dx + dy * dy;
      r2_reach = std::max(r2_reach, r2);
      // Column: 0 inside e_0, 1 + j in [e_j, e_j+1), n_given + 1 beyond (the
      // last given bin is closed): the number of edges at or below R, counted
      // without branches.
      int col = 0;
      for (std::size_t j = 0; j < e2.size(); ++j) col += r2 >= e2[j];
      if (col == n_given + 1 && r2 == e2.back()) col = n_given;
      if (col != run_col) {
        flush();
        run_col = col;
        run_acc = run_light = 0.0;
        run_seen = false;
        any_inside = any_inside || col == 0;
        any_beyond = any_beyond || col == n_given + 1;
      }
      const double wf = c.weight * f[c.index];
      run_acc += wf * dx;
      run_light += wf;
      run_seen = run_seen || wf != 0.0;
    }
    flush();
    for (int j = 0; j < n_cols; ++j) {
      kx(r, j) = acc[static_cast<std::size_t>(j)];
      n_seen[static_cast<std::size_t>(j)] += seen[static_cast<std::size_t>(j)];
    }
  }
  // The cells' reach over every laid slit (geometry, as the edges).
  for (std::size_t k = 0; k < slits.size(); ++k) {
    if (std::find(rows.begin(), rows.end(), k) != rows.end()) continue;
    for (const SlitCell& c : slits[k].cells) {
      const double dx = c.x_kpc - xc_kpc, dy = c.y_kpc * inv_cos;
      r2_reach = std::max(r2_reach, dx * dx + dy * dy);
    }
  }
  const double r_reach = std::sqrt(r2_reach);

  // The bins: light inside the first edge or beyond the last has a speed of
  // its own, solved as a bin (flagged) so that it does not bias its neighbours.
  std::vector<int> cols;
  const bool inner_extra = e.front() > 0.0 && any_inside;
  if (inner_extra) {
    RadialBin b;
    b.r_in_kpc = 0.0;
    b.r_out_kpc = e.front();
    b.reason =
        "outside tw.twr.bins_kpc: solved as a bin of its own so that its light does not bias the others";
    res.bins.push_back(b);
    cols.push_back(0);
  }
  for (int j = 0; j < n_given; ++j) {
    RadialBin b;
    b.r_in_kpc = e[static_cast<std::size_t>(j)];
    b.r_out_kpc = e[static_cast<std::size_t>(j) + 1];
    res.bins.push_back(b);
    cols.push_back(j + 1);
  }
  if (r_reach > e.back() && any_beyond) {
    RadialBin b;
    b.r_in_kpc = e.back();
    b.r_out_kpc = r_reach;
    b.reason = "outside the bins: the slits' light beyond the last edge, solved as a bin of its own";
    res.bins.push_back(b);
    cols.push_back(n_given + 1);
  }
  const int n = static_cast<int>(res.bins.size());
  for (int j = 0; j < n; ++j) {
    res.bins[static_cast<std::size_t>(j)].light =
        light[static_cast<std::size_t>(cols[static_cast<std::size_t>(j)])];
    res.bins[static_cast<std::size_t>(j)].n_slits =
        n_seen[static_cast<std::size_t>(cols[static_cast<std::size_t>(j)])];
  }
  if (rows.empty()) return undefined_all("no usable slit");
  if (!(sin_i > 0.0)) return undefined_all("inclination 0 deg: Omega_p sin i cannot be deprojected");
  if (!(cos_i > 1.0e-6)) return undefined_all("edge-on disk: the slits' radii cannot be deprojected");

  // M_kj = sin i K_kj / S_k and d_k = (A_k - Vsys S_k) / S_k = <V>_k - Vsys:
  // each row is the slit's <V> equation, as TW fitting weighs its slits.
  Mat mm(m, n);
  Vec d(m);
  for (int r = 0; r < m; ++r) {
    const SlitSums& s = sums[rows[static_cast<std::size_t>(r)]];
    for (int j = 0; j < n; ++j) mm(r, j) = kx(r, cols[static_cast<std::size_t>(j)]) * (sin_i / s.sigma);
    d(r) = (s.v_sigma - vsys_kms * s.sigma) / s.sigma;
  }
  res.n_slits = m;

  // The unregularised system: rank and resolution from the SVD (the
  // resolution of a pseudo-inverse is the projector on M's row space; a bin
  // with 1 - R_jj > 1e-6 moves along a null direction: under-determined).
  // Most views are well conditioned: when the Gram matrix M^T M has
  // eigenvalues within 1e6 of each other (cond M < 1e3, so its inverse
  // loses at most ~1e-10) M has full rank, R = I, and the least squares is
  // its Cholesky solve; only the others pay for the SVD (10 us against 3 us
  // for 40 slits and 5 bins: a quarter of a TWR solve, docs/PERFORMANCE.md).
  const Mat gram = mm.transpose() * mm;
  const Eigen::SelfAdjointEigenSolver<Mat> gram_eig(gram, Eigen::EigenvaluesOnly);
  const Vec& ev = gram_eig.eigenvalues();  // increasing
  const bool well_conditioned = gram_eig.info() == Eigen::Success && ev.size() > 0 &&
                                ev(ev.size() - 1) > 0.0 && ev(0) > 1.0e-6 * ev(ev.size() - 1);
  int rank = n;
  Vec res_unreg = Vec::Ones(n);
  std::optional<Eigen::JacobiSVD<Mat>> svd;
  if (!well_conditioned) {
    svd.emplace(mm, Eigen::ComputeThinU | Eigen::ComputeThinV);
    const Vec& sv = svd->singularValues();
    const double smax = sv.size() > 0 ? sv(0) : 0.0;
    const double tol = 1.0e-9 * smax;
    rank = 0;
    for (int i = 0; i < sv.size(); ++i)
      if (sv(i) > tol) ++rank;
    const Mat vr = svd->matrixV().leftCols(rank);
    res_unreg = (vr * vr.transpose()).diagonal();
  }
  res.rank = rank;

  Solve sol;
  Mat l;
  const bool regularised = options.regularisation != RadialRegularisation::none;
  if (!regularised) {
    res.lambda_rule = "none";
    l = Mat::Zero(0, n);
    if (svd) {
      const Vec& sv = svd->singularValues();
      Vec inv = Vec::Zero(sv.size());
      for (int i = 0; i < rank; ++i) inv(i) = 1.0 / sv(i);
      sol.p = svd->matrixV() * inv.asDiagonal() * svd->matrixU().transpose();
    } else {
      sol.p = gram.llt().solve(mm.transpose());
    }
    sol.omega = sol.p * d;
    sol.trace_hat = rank;
    sol.rss = (d - mm * sol.omega).squaredNorm();
  } else {
    l = penalty_matrix(options.regularisation, n);
    const double lnorm = l.squaredNorm();
    const double scale = lnorm > 0.0 ? std::sqrt(mm.squaredNorm() / lnorm) : 1.0;
    if (options.lambda) {
      res.lambda = *options.lambda;
      res.lambda_rule = "given";
    } else {
      // Generalised cross-validation (Golub, Heath & Wahba 1979): lambda
      // minimising m RSS / (m - tr H)^2 on a grid of 0.1 dex over lambda /
      // scale in [1e-6, 1e3], scale = ||M||_F / ||L||_F. A lambda leaving
      // less than half a residual degree of freedom is skipped. The grid is
      // searched every 0.5 dex, then at 0.1 dex within 0.4 dex of the best
      // point (29 solves instead of 91; the same point of the 0.1-dex grid
      // wherever GCV has one minimum at that resolution).
      double best = 0.0, best_gcv = 0.0;
      int best_t = 0;
      bool found = false;
      const auto try_t = [&](int t) {
        const double lam = scale * std::pow(10.0, 0.1 * t);
        const Solve s = solve_at(mm, d, l, lam);
        const double dof = m - s.trace_hat;
        if (!(dof > 0.5)) return;
        const double gcv = m * s.rss / (dof * dof);
        if (!found || gcv < best_gcv || (gcv == best_gcv && t < best_t)) {
          best = lam;
          best_gcv = gcv;
          best_t = t;
          found = true;
        }
      };
      for (int t = -60; t <= 30; t += 5) try_t(t);
      if (found) {
        const int centre = best_t;
        for (int t = std::max(-60, centre - 4); t <= std::min(30, centre + 4); ++t)
          if (t != centre) try_t(t);
      }
      if (found) {
        res.lambda = best;
        res.lambda_rule = "gcv";
      } else {
        res.lambda = scale;
        res.lambda_rule = "gcv undefined (no residual degree of freedom at any lambda): lambda = ||M||/||L||";
      }
    }
    sol = solve_at(mm, d, l, *res.lambda);
  }
  res.effective_dof = sol.trace_hat;
  res.rms_residual_kms = std::sqrt(sol.rss / m);
  const Vec resolution = (sol.p * mm).diagonal();
  // The least-squares covariance, sigma^2 P P^T with sigma^2 from the
  // residuals (sigma^2 = RSS / (m - tr H)): the slits treated as independent.
  const double dof = m - sol.trace_hat;
  std::optional<Vec> ls_err;
  if (dof > 0.5) ls_err = ((sol.p * sol.p.transpose()).diagonal() * (sol.rss / dof)).cwiseSqrt();

  int n_defined = 0;
  for (int j = 0; j < n; ++j) {
    RadialBin& b = res.bins[static_cast<std::size_t>(j)];
    const bool extra = !b.reason.empty();
    if (extra)
      b.status = TwStatus::flagged;
    else
      b.status = TwStatus::ok;
    if (!(b.light > 0.0)) {
      degrade(b.status, b.reason, TwStatus::undefined,
              b.r_in_kpc >= r_reach
                  ? "beyond the slits' reach: their cells reach R = " + fmt4(r_reach) + " kpc"
                  : "beyond the light: no usable slit has flux in this bin");
      continue;
    }
    const bool undetermined = 1.0 - res_unreg(j) > 1.0e-6;
    const std::string why_under = "under-determined: the slits' light in this bin (" +
                                  std::to_string(b.n_slits) + " slits; rank " + std::to_string(rank) +
                                  " of " + std::to_string(n) +
                                  " bins) does not separate its speed from the other bins'";
    if (undetermined && !regularised) {
      degrade(b.status, b.reason, TwStatus::undefined, why_under);
      continue;
    }
    const double om = sol.omega(j);
    if (!std::isfinite(om)) {
      degrade(b.status, b.reason, TwStatus::undefined, "non-finite solution");
      continue;
    }
    b.omega_p = om;
    b.resolution = std::clamp(resolution(j), 0.0, 1.0);
    if (ls_err && std::isfinite((*ls_err)(j))) b.omega_err_least_squares = (*ls_err)(j);
    if (regularised && *b.resolution < options.min_resolution)
      degrade(b.status, b.reason, TwStatus::flagged,
              "regularisation-dominated: the data set " + fmt4(*b.resolution) + " of this bin's value (< " +
                  fmt4(options.min_resolution) + ")" + (undetermined ? "; " + why_under : ""));
    else if (undetermined)
      degrade(b.status, b.reason, TwStatus::flagged, why_under + " (set by the regularisation)");
    if (om < 0.0) degrade(b.status, b.reason, TwStatus::flagged, "negative Omega_p");
    ++n_defined;
  }
  res.status = TwStatus::ok;
  if (m < n) {
    const std::string few = std::to_string(m) + " usable slits for " + std::to_string(n) + " bins";
    degrade(res.status, res.reason, TwStatus::flagged, few);
    for (auto& b : res.bins)
      if (b.omega_p) degrade(b.status, b.reason, TwStatus::flagged, few);
  }
  if (n_defined == 0) degrade(res.status, res.reason, TwStatus::undefined, "no bin determined");
  return res;
}

namespace {
enum class Spread { jackknife, bootstrap, monte_carlo };

void bin_spreads(std::span<const RadialTwResult* const> draws, Spread kind, RadialTwResult& res) {
  const std::size_t k = draws.size();
  if (k < 2) return;
  for (std::size_t j = 0; j < res.bins.size(); ++j) {
    RadialBin& b = res.bins[j];
    if (!b.omega_p) continue;
    std::vector<double> t;
    for (const RadialTwResult* dr : draws) {
      const RadialBin* match = nullptr;
      // By the inner edge: the replicas have the measurement's edges, but the
      // outer edge of the bin beyond them (the cells' reach) moves with each
      // replica's Xc.
      for (const RadialBin& c : dr->bins)
        if (c.r_in_kpc == b.r_in_kpc) match = &c;
      if (match == nullptr || !match->omega_p) break;
      t.push_back(*match->omega_p);
    }
    if (t.size() != k) continue;
    double mean = 0.0;
    for (const double v : t) mean += v;
    mean /= static_cast<double>(k);
    double ss = 0.0;
    for (const double v : t) ss += (v - mean) * (v - mean);
    if (kind == Spread::jackknife)
      b.omega_err_particle_jackknife = std::sqrt((k - 1.0) / k * ss);
    else if (kind == Spread::bootstrap)
      b.omega_err_particle_bootstrap = std::sqrt(ss / (k - 1.0));
    else
      b.omega_err_monte_carlo = std::sqrt(ss / (k - 1.0));
  }
}
}  // namespace

void radial_tw_resamples(std::span<const RadialTwResult* const> draws, bool jackknife, RadialTwResult& res) {
  bin_spreads(draws, jackknife ? Spread::jackknife : Spread::bootstrap, res);
}

void radial_tw_monte_carlo(std::span<const RadialTwResult* const> draws, RadialTwResult& res) {
  bin_spreads(draws, Spread::monte_carlo, res);
}

std::string radial_two_pattern_reason(const RadialTwResult& res) {
  // Bins inside the given edges, defined, positive, with an error, and set
  // mostly by the data (resolution >= 0.5): flagged only for how their error
  // was obtained is fine (without particles that is the least-squares one).
  const auto usable = [&res](const RadialBin& b) {
    return b.status != TwStatus::undefined && b.omega_p && *b.omega_p > 0.0 && b.omega_err &&
           *b.omega_err > 0.0 && !res.edges_kpc.empty() && b.r_in_kpc >= res.edges_kpc.front() &&
           b.r_out_kpc <= res.edges_kpc.back() && (!b.resolution || *b.resolution >= 0.5);
  };
  double best = 0.0;
  std::size_t bj = 0, bk = 0;
  for (std::size_t j = 0; j < res.bins.size(); ++j) {
    for (std::size_t k = j + 1; k < res.bins.size(); ++k) {
      const RadialBin &a = res.bins[j], &b = res.bins[k];
      if (!usable(a) || !usable(b)) continue;
      const double diff = std::fabs(*a.omega_p - *b.omega_p);
      const double z = diff / std::hypot(*a.omega_err, *b.omega_err);
      // 4 sigma and 10%: at 3 sigma and 5% (and errors without the map-noise
      // Monte Carlo) a bar-only model raised it in 3 of 18 views; at 4 sigma
      // and 10% with the final errors in 0 of 72, the model with its spiral
      // in 7 of 18 (docs/VALIDATION.md).
      if (z > 4.0 && diff > 0.10 * 0.5 * std::fabs(*a.omega_p + *b.omega_p) && z > best) {
        best = z;
        bj = j;
        bk = k;
      }
    }
  }
  if (best == 0.0) return {};
  const RadialBin &a = res.bins[bj], &b = res.bins[bk];
  // How far the outer pattern reaches: the ok bins beyond a that agree with b within 3 sigma.
  double reach_in = b.r_in_kpc, reach_out = b.r_out_kpc;
  for (std::size_t k = bj + 1; k < res.bins.size(); ++k) {
    const RadialBin& c = res.bins[k];
    if (!usable(c)) continue;
    if (std::fabs(*c.omega_p - *b.omega_p) <= 3.0 * std::hypot(*c.omega_err, *b.omega_err)) {
      reach_in = std::min(reach_in, c.r_in_kpc);
      reach_out = std::max(reach_out, c.r_out_kpc);
    }
  }
  return "radial TW: two pattern speeds, " + fmt4(*a.omega_p) + " +- " + fmt4(*a.omega_err) +
         " at R = " + fmt4(a.r_in_kpc) + "-" + fmt4(a.r_out_kpc) + " kpc and " + fmt4(*b.omega_p) + " +- " +
         fmt4(*b.omega_err) + " at R = " + fmt4(b.r_in_kpc) + "-" + fmt4(b.r_out_kpc) + " kpc (" +
         fmt4(best) + " sigma; the second pattern's bins span R = " + fmt4(reach_in) + "-" + fmt4(reach_out) +
         " kpc): a single-speed TW mixes them";
}

void radial_tw_adopt_errors(RadialTwResult& res) {
  for (RadialBin& b : res.bins) {
    if (!b.omega_p) continue;
    const std::optional<double> particles =
        b.omega_err_particle_bootstrap ? b.omega_err_particle_bootstrap : b.omega_err_particle_jackknife;
    if (particles) {
      b.omega_err = particles;
      b.omega_err_method = b.omega_err_particle_bootstrap ? "particle_bootstrap" : "particle_jackknife";
      if (b.omega_err_monte_carlo) {
        b.omega_err = std::hypot(*particles, *b.omega_err_monte_carlo);
        b.omega_err_method += "+monte_carlo";
      }
    } else if (b.omega_err_monte_carlo) {
      b.omega_err = b.omega_err_monte_carlo;
      b.omega_err_method = "monte_carlo";
    } else if (b.omega_err_least_squares) {
      // On the built-in galaxy it was 12-65x the particle jackknife in the
      // bins and 15x below it beyond them (docs/VALIDATION.md): no error bar.
      b.omega_err = b.omega_err_least_squares;
      b.omega_err_method = "least_squares";
      degrade(b.status, b.reason, TwStatus::flagged,
              "omega_err from the least-squares covariance (the slits taken as independent): not a tested "
              "error bar");
    } else {
      b.omega_err.reset();
      b.omega_err_method.clear();
      degrade(b.status, b.reason, TwStatus::flagged, "no omega_err");
    }
  }
}

}  // namespace detail
}  // namespace twcore
