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

BarLengthCriterion contrast_criterion(const std::vector<FourierAnnulus>& prof, std::size_t min_n) {
  BarLengthCriterion c{"contrast", std::nullopt, ""};
  std::optional<std::size_t> top;
  double lo = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < prof.size(); ++k) {
    if (prof[k].n < min_n) continue;
    const double r = contrast(prof[k]);
    if (!top || r > contrast(prof[*top])) top = k;
    lo = std::min(lo, r);
  }
  if (!top || !std::isfinite(contrast(prof[*top]))) {
    c.note = "no finite bar/interbar contrast (A2 >= 1/2 or no usable annulus)";
    return c;
  }
  const double hi = contrast(prof[*top]);
  // The bar is where the contrast exceeds half-way between its extremes (the
  // full width at half maximum of I_b / I_ib).
  const double level = lo + 0.5 * (hi - lo);
  std::size_t prev = *top;
  for (std::size_t k = *top + 1; k < prof.size(); ++k) {
    if (prof[k].n < min_n) continue;
    const double r = contrast(prof[k]);
    if (r < level) {
      c.kpc = crossing(prof[prev].r_mean_kpc, contrast(prof[prev]), prof[k].r_mean_kpc, r, level);
      c.note = cat("I_b/I_ib falls below ", level, ", half-way between its minimum ", lo, " and maximum ", hi,
                   " (Aguerri et al. 2000)");
      return c;
    }
    prev = k;
  }
  c.note = "I_b/I_ib stays above half maximum out to the end of the profile";
  return c;
}

// The first maximum of the ellipticity profile and the
// first minimum after it (the paper, Sect. 3.1, after IRAF Ellipse).
void ellipse_criteria(const std::vector<Isophote>& iso, const BarRegion& bar, BarLengths& out) {
  BarLengthCriterion cmax{"ellipse_max", std::nullopt, ""}, cmin{"ellipse_min", std::nullopt, ""};
  const std::size_t n = iso.size();
  if (n < 5) {
    cmax.note = cmin.note = cat("only ", n, " isophotes fitted");
    out.criteria.push_back(cmax);
    out.criteria.push_back(cmin);
    return;
  }
  std::vector<double> e(n);
  for (std::size_t k = 0; k < n; ++k) e[k] = iso[k].ellipticity;
  // The first maximum: the highest point of the first peak that stands out,
  // i.e. the running maximum once the profile has fallen below it by the
  // prominence max(0.05, 0.2 eps_max) (a plateau's noise makes no peak).
  const auto prominence = [](double top) { return std::max(0.05, 0.2 * top); };
  std::optional<std::size_t> kmax;
  std::size_t run = 0;
  for (std::size_t k = 1; k < n && iso[k].sma_kpc <= 2.0 * bar.r_outer_kpc; ++k) {
    if (e[k] > e[run]) run = k;
    if (e[k] < e[run] - prominence(e[run])) {
      kmax = run;
      break;
    }
  }
  if (!kmax) {
    cmax.note = cmin.note = "no peak of the ellipticity profile within twice the bar region";
    out.criteria.push_back(cmax);
    out.criteria.push_back(cmin);
    return;
  }
  cmax.kpc = iso[*kmax].sma_kpc;
  cmax.note = cat("ellipticity ", iso[*kmax].ellipticity, " at its first maximum");
  out.ellipticity_max = iso[*kmax].ellipticity;
  // The first minimum after it: the first isophote below the peak by more
  // than the prominence that the next 0.5 kpc of the profile do not undercut
  // by more than 0.01 (the ellipticity noise of 1e6-particle isophotes). On a
  // profile that rises again this is the minimum (within 0.01); on one that
  // stays flat, as beyond a bar fading into a round disk, it is where the
  // decline ends, not a noise dip further out.
  const double floor = e[*kmax] - prominence(e[*kmax]);
  constexpr double eta = 0.01, reach_kpc = 0.5;
  for (std::size_t k = *kmax + 1; k < n; ++k) {
    if (e[k] >= floor) continue;
    double ahead = e[k];
    for (std::size_t j = k + 1; j < n && iso[j].sma_kpc <= iso[k].sma_kpc + reach_kpc; ++j)
      ahead = std::min(ahead, e[j]);
    if (e[k] <= ahead + eta) {
      cmin.kpc = iso[k].sma_kpc;
      cmin.note = cat("ellipticity ", iso[k].ellipticity, " at the first minimum after the maximum");
      break;
    }
  }
  if (!cmin.kpc) cmin.note = "the ellipticity does not turn up again within the fitted isophotes";
  out.criteria.push_back(cmax);
  out.criteria.push_back(cmin);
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
  ellipse_criteria(isophotes, bar, out);
  return out;
}

}  // namespace mock
