// The bar half-length by the criteria of docs/INTRINSIC.md, each reported.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "intrinsic/intrinsic_detail.hpp"
#include "mock/intrinsic_profiles.hpp"
#include "twcore/units.hpp"

namespace mock {

using detail::cat;

void BarLengthOptions::validate() const {
  twcore::require<twcore::ConfigError>(
      phase_tolerance_deg > 0.0 && phase_tolerance_deg < 90.0,
      cat("bar length: phase_tolerance_deg = ", phase_tolerance_deg, ": must be in (0, 90)"));
  twcore::require<twcore::ConfigError>(a2_fraction > 0.0 && a2_fraction < 1.0,
                                       cat("bar length: a2_fraction = ", a2_fraction, ": must be in (0, 1)"));
  twcore::require<twcore::ConfigError>(significance >= 0.0,
                                       cat("bar length: significance = ", significance, ": must be >= 0"));
  twcore::require<twcore::ConfigError>(min_annulus_particles >= 2,
                                       "bar length: min_annulus_particles must be >= 2");
}

const BarLengthCriterion* BarLengths::find(const std::string& name) const {
  for (const auto& c : criteria)
    if (c.name == name) return &c;
  return nullptr;
}

namespace {

// The radius where f crosses `level` between (r0, f0) and (r1, f1), linearly.
double crossing(double r0, double f0, double r1, double f1, double level) {
  if (f0 == f1) return 0.5 * (r0 + r1);
  return r0 + (level - f0) * (r1 - r0) / (f1 - f0);
}

// Aguerri et al. (2000), Sect. 3.2: the intensity along the bar's major axis
// over that along its minor axis, from the even Fourier terms; with
// I_m / I_0 = 2 A_m (A_m = |sum mu e^{im theta}| / sum mu),
// I_b / I_ib = (1 + 2 (A2 + A4 + A6)) / (1 - 2 A2 + 2 A4 - 2 A6).
double contrast(const FourierAnnulus& a) {
  const double num = 1.0 + 2.0 * (a.a[2] + a.a[4] + a.a[6]);
  const double den = 1.0 - 2.0 * a.a[2] + 2.0 * a.a[4] - 2.0 * a.a[6];
  return den > 0.0 ? num / den : std::numeric_limits<double>::infinity();
}

BarLengthCriterion phase_criterion(const std::vector<FourierAnnulus>& prof, const BarRegion& bar,
                                   const BarLengthOptions& o, std::size_t min_n) {
  BarLengthCriterion c{"phase", std::nullopt, ""};
  const double tol = twcore::units::deg_to_rad(o.phase_tolerance_deg);
  std::size_t prev = bar.peak;
  double prev_dev =
      std::fabs(angle_difference(prof[bar.peak].bar_angle_rad(), bar.angle_rad, std::numbers::pi));
  for (std::size_t k = bar.peak + 1; k < prof.size(); ++k) {
    const FourierAnnulus& a = prof[k];
    if (a.n < min_n) continue;
    if (a.a[2] < o.significance * a.a2_err) {
      c.kpc = a.r_inner_kpc;
      c.note = cat("A2 = ", a.a[2], " at R = ", a.r_mean_kpc, " kpc is below ", o.significance,
                   " errors before the bar angle departed by ", o.phase_tolerance_deg, " deg");
      return c;
    }
    const double dev = std::fabs(angle_difference(a.bar_angle_rad(), bar.angle_rad, std::numbers::pi));
    if (dev > tol) {
      c.kpc = crossing(prof[prev].r_mean_kpc, prev_dev, a.r_mean_kpc, dev, tol);
      c.note = cat("bar angle departs from the bar region's by more than ", o.phase_tolerance_deg, " deg");
      return c;
    }
    prev = k;
    prev_dev = dev;
  }
  c.note = "the bar angle stays within the tolerance out to the end of the profile";
  return c;
}

BarLengthCriterion a2_criterion(const std::vector<FourierAnnulus>& prof, const BarRegion& bar,
                                const BarLengthOptions& o, std::size_t min_n) {
  BarLengthCriterion c{"a2_fraction", std::nullopt, ""};
  const double level = o.a2_fraction * bar.a2_max;
  std::size_t prev = bar.peak;
  for (std::size_t k = bar.peak + 1; k < prof.size(); ++k) {
    if (prof[k].n < min_n) continue;
    if (prof[k].a[2] < level) {
      c.kpc = crossing(prof[prev].r_mean_kpc, prof[prev].a[2], prof[k].r_mean_kpc, prof[k].a[2], level);
      c.note = cat("A2 falls to ", o.a2_fraction, " of its maximum ", bar.a2_max);
      return c;
    }
    prev = k;
  }
  c.note = cat("A2 stays above ", o.a2_fraction, " of its maximum out to the end of the profile");
  return c;
}

// The contrast profile smoothed against the shot noise of single annuli:
// a running median of three usable annuli, then a running mean of three
// (Tukey's 3R + H, one pass each), so that neither the extremes nor the
// crossing rest on one noisy annulus. Unusable annuli (fewer than min_n
// particles) stay NaN and are skipped.
std::vector<double> smoothed_contrast(const std::vector<FourierAnnulus>& prof, std::size_t min_n) {
  std::vector<std::size_t> use;
  for (std::size_t k = 0; k < prof.size(); ++k)
    if (prof[k].n >= min_n) use.push_back(k);
  std::vector<double> raw(use.size()), med(use.size()),
      out(prof.size(), std::numeric_limits<double>::quiet_NaN());
  for (std::size_t i = 0; i < use.size(); ++i) raw[i] = contrast(prof[use[i]]);
  for (std::size_t i = 0; i < use.size(); ++i) {
    if (i == 0 || i + 1 == use.size()) {
      med[i] = raw[i];
      continue;
    }
    double a = raw[i - 1], b = raw[i], c = raw[i + 1];
    if (a > b) std::swap(a, b);
    if (b > c) std::swap(b, c);
    if (a > b) std::swap(a, b);
    med[i] = b;
  }
  for (std::size_t i = 0; i < use.size(); ++i) {
    const std::size_t lo = i == 0 ? 0 : i - 1, hi = std::min(use.size() - 1, i + 1);
    double s = 0.0;
    for (std::size_t j = lo; j <= hi; ++j) s += med[j];
    out[use[i]] = s / static_cast<double>(hi - lo + 1);
  }
  return out;
}

BarLengthCriterion contrast_criterion(const std::vector<FourierAnnulus>& prof, std::size_t min_n) {
  BarLengthCriterion c{"contrast", std::nullopt, ""};
  const std::vector<double> f = smoothed_contrast(prof, min_n);
  // The extremes over the annuli where the truncated series is finite: where
  // 1 - 2A2 + 2A4 - 2A6 <= 0 (a strong bar's A2 near 1/2) the ratio is
  // undefined, not large, and must not set the half-way level.
  std::optional<std::size_t> top;
  double lo = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < prof.size(); ++k) {
    if (!std::isfinite(f[k])) continue;
    if (!top || f[k] > f[*top]) top = k;
    lo = std::min(lo, f[k]);
  }
  if (!top) {
    c.note = "no finite bar/interbar contrast (A2 >= 1/2 or no usable annulus)";
    return c;
  }
  const double hi = f[*top];
  // The bar is where the contrast exceeds half-way between its extremes (the
  // full width at half maximum of I_b / I_ib), outward from the maximum. An
  // annulus where the series is undefined is one where A2 is too large for
  // it: inside the bar, above the level.
  const double level = lo + 0.5 * (hi - lo);
  std::size_t prev = *top;
  for (std::size_t k = *top + 1; k < prof.size(); ++k) {
    if (prof[k].n < min_n) continue;
    if (!std::isfinite(f[k])) {
      prev = k;
      continue;
    }
    if (f[k] < level) {
      const double fp = std::isfinite(f[prev]) ? f[prev] : hi;
      c.kpc = crossing(prof[prev].r_mean_kpc, fp, prof[k].r_mean_kpc, f[k], level);
      c.note = cat("I_b/I_ib (smoothed over 3 annuli) falls below ", level, ", half-way between its minimum ",
                   lo, " and maximum ", hi, " (Aguerri et al. 2000)");
      return c;
    }
    prev = k;
  }
  c.note = "I_b/I_ib stays above half maximum out to the end of the profile";
  return c;
}

// The ellipticity noise allowed for by the ellipse criteria: 0.01 for an
// image of 1e6 particles (the scatter of successive isophotes' ellipticity
// measured on the built-in galaxy), scaled as 1/sqrt(N), the shot noise of
// the image at a fixed geometry; at most 0.1.
double ellipticity_noise(std::size_t n_particles) {
  if (n_particles == 0) return 0.1;
  return std::min(0.1, 0.01 * std::sqrt(1.0e6 / static_cast<double>(n_particles)));
}

// The first maximum of the ellipticity profile and the first minimum after
// it (the paper, Sect. 3.1, after IRAF Ellipse), over converged isophotes.
void ellipse_criteria(const std::vector<Isophote>& all, const BarRegion& bar, std::size_t n_particles,
                      BarLengths& out) {
  BarLengthCriterion cmax{"ellipse_max", std::nullopt, ""}, cmin{"ellipse_min", std::nullopt, ""};
  std::vector<Isophote> iso;
  for (const Isophote& i : all)
    if (i.converged) iso.push_back(i);
  const std::size_t n = iso.size();
  const auto done = [&] {
    out.criteria.push_back(cmax);
    out.criteria.push_back(cmin);
  };
  if (n < 5) {
    cmax.note = cmin.note = cat("only ", n, " converged isophotes (of ", all.size(), " fitted)");
    return done();
  }
  std::vector<double> e(n);
  for (std::size_t k = 0; k < n; ++k) e[k] = iso[k].ellipticity;
  const double eta = ellipticity_noise(n_particles);
  // A rise or fall is real when it exceeds 2 eta (two noise allowances), a
  // peak stands out when the profile falls below it by the prominence
  // max(0.05, 0.2 eps_max, 2 eta) (a plateau's noise makes no peak).
  const double rise = 2.0 * eta;
  const auto prominence = [&](double top) { return std::max({0.05, 0.2 * top, rise}); };
  // The first real minimum: within twice the bar region, the lowest
  // isophote since the highest one so far, at least the prominence below
  // that one, after which the profile rises by more than `rise` before it
  // goes lower (noise dips and bumps smaller than that are passed over).
  std::optional<std::size_t> kmin;
  std::size_t top = 0, low = 0;
  std::size_t end = n;
  for (std::size_t k = 1; k < n; ++k) {
    if (iso[k].sma_kpc > 2.0 * bar.r_outer_kpc) {
      end = k;
      break;
    }
    if (e[k] > e[top]) {
      top = low = k;
      continue;
    }
    if (e[k] < e[low]) low = k;
    // The bar ends beyond where its m = 2 phase is coherent (bar.r_inner):
    // a dip inside that is the centre's noise (a few hundred particles in
    // the innermost isophotes), not the bar's end.
    if (e[k] > e[low] + rise && e[low] < e[top] - prominence(e[top]) && iso[low].sma_kpc >= bar.r_inner_kpc) {
      kmin = low;
      break;
    }
  }
  // Without a rise after it (a flat floor beyond a bar fading into a round
  // disk): where the decline ends, the first isophote that the next 0.5 kpc
  // of the profile do not undercut by more than eta.
  bool floor_rule = false;
  if (!kmin) {
    for (std::size_t k = 1; k < end; ++k) {
      double ahead = e[k];
      for (std::size_t j = k + 1; j < end && iso[j].sma_kpc <= iso[k].sma_kpc + 0.5; ++j)
        ahead = std::min(ahead, e[j]);
      double peak = e[0];
      for (std::size_t j = 0; j < k; ++j) peak = std::max(peak, e[j]);
      if (e[k] < peak - prominence(peak) && e[k] <= ahead + eta && iso[k].sma_kpc >= bar.r_inner_kpc) {
        kmin = k;
        floor_rule = true;
        break;
      }
    }
  }
  // The first maximum: the most elongated isophote inside that minimum, if
  // the profile rose to it by more than `rise` (so never the innermost
  // isophote: a profile that only declines from the centre has its peak
  // unresolved there).
  const std::size_t stop = kmin ? *kmin : end;
  std::size_t kmax = 0;
  for (std::size_t k = 1; k < stop; ++k)
    if (e[k] > e[kmax]) kmax = k;
  double below = e[kmax];
  for (std::size_t k = 0; k < kmax; ++k) below = std::min(below, e[k]);
  const bool resolved_max = kmax > 0 && e[kmax] > below + rise;
  if (resolved_max) {
    cmax.kpc = iso[kmax].sma_kpc;
    cmax.note = cat("ellipticity ", iso[kmax].ellipticity, " at its first maximum (", e[kmax] - below,
                    " above the isophotes inside it)");
    out.ellipticity_max = iso[kmax].ellipticity;
  } else {
    cmax.note =
        cat("no maximum rising more than ", rise,
            " (twice the noise allowance for this particle number) above the isophotes inside it: the "
            "ellipticity declines from the innermost converged isophote");
  }
  if (!kmin) {
    cmin.note = "the ellipticity does not reach a minimum within twice the bar region";
  } else if (e[*kmin] > e[kmax] - prominence(e[kmax])) {
    cmin.note = cat("the minimum at ", iso[*kmin].sma_kpc, " kpc lies less than the prominence ",
                    prominence(e[kmax]), " below the maximum inside it");
  } else {
    cmin.kpc = iso[*kmin].sma_kpc;
    // The width of the minimum: the run of isophotes around it within eta.
    std::size_t lo = *kmin, hi = *kmin;
    while (lo > 0 && e[lo - 1] <= e[*kmin] + eta) --lo;
    while (hi + 1 < end && e[hi + 1] <= e[*kmin] + eta) ++hi;
    cmin.err_kpc = 0.5 * (iso[hi].sma_kpc - iso[lo].sma_kpc);
    cmin.note = floor_rule ? cat("ellipticity ", iso[*kmin].ellipticity,
                                 " where the decline ends (no rise of more than ", rise, " after it)")
                           : cat("ellipticity ", iso[*kmin].ellipticity,
                                 " at the first minimum, before a rise of more than ", rise);
  }
  done();
}

}  // namespace

AnnulusRange coherent_region(const std::vector<FourierAnnulus>& prof, const BarRegion& bar,
                             const BarLengthOptions& o) {
  o.validate();
  twcore::require(bar.last < prof.size() && bar.first <= bar.last,
                  "coherent_region: the bar region does not belong to this profile");
  const double tol = twcore::units::deg_to_rad(o.phase_tolerance_deg);
  const auto coherent = [&](std::size_t k) {
    const FourierAnnulus& a = prof[k];
    return a.n >= o.min_annulus_particles && a.a[2] >= o.significance * a.a2_err &&
           std::fabs(angle_difference(a.bar_angle_rad(), bar.angle_rad, std::numbers::pi)) <= tol;
  };
  AnnulusRange r{bar.first, bar.last, 0.0, 0.0, 0};
  while (r.first > 0 && coherent(r.first - 1)) --r.first;
  while (r.last + 1 < prof.size() && coherent(r.last + 1)) ++r.last;
  r.r_inner_kpc = prof[r.first].r_inner_kpc;
  r.r_outer_kpc = prof[r.last].r_outer_kpc;
  for (std::size_t k = r.first; k <= r.last; ++k) r.n += prof[k].n;
  return r;
}

BarLengths bar_lengths(const std::vector<FourierAnnulus>& profile, const BarRegion& bar,
                       const std::vector<Isophote>& isophotes, const BarLengthOptions& options) {
  options.validate();
  twcore::require(bar.peak < profile.size(), "bar_lengths: the bar region does not belong to this profile");
  const std::size_t min_n = options.min_annulus_particles;
  BarLengths out;
  out.criteria.push_back(phase_criterion(profile, bar, options, min_n));
  out.criteria.push_back(a2_criterion(profile, bar, options, min_n));
  out.criteria.push_back(contrast_criterion(profile, min_n));
  std::size_t n_particles = 0;
  for (const auto& a : profile) n_particles += a.n;
  ellipse_criteria(isophotes, bar, n_particles, out);
  return out;
}

}  // namespace mock
