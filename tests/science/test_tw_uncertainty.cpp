// Error bars that mean what they say (issue 8; docs/VALIDATION.md, check
// 14): coverage of the default error bar over independent realisations
// of the built-in galaxy, and the two-inner-slit case against the particle
// bootstrap.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>

#include "science_support.hpp"

using namespace science;

namespace {

// The 12 favourable views of the Xc/Vsys check (paper Sect. 3.4).
const std::vector<std::pair<double, double>>& coverage_views() {
  static const std::vector<std::pair<double, double>> v = {{20, 30},  {20, 60},  {45, 30},  {45, 60},
                                                           {70, 30},  {70, 60},  {110, 30}, {110, 60},
                                                           {135, 30}, {135, 60}, {160, 30}, {160, 60}};
  return v;
}

}  // namespace

// 6 seeds x 12 views = 72 independent cases (each seed is an independent
// particle realisation of the model; the views of one seed share particles,
// but a view's error is dominated by the particles its slits see). Paper
// defaults, inner slits, particle noise only, the default estimator (Xc from
// the light, Vsys by least squares; omega_err = particle jackknife, 16
// groups). Acceptance (issue 8): the fraction with |Omega_p - Omega_b| <
// 1 sigma in [0.55, 0.80] and < 2 sigma >= 0.90, for TW averaging and
// fitting. For reference the slit-based estimates are counted too: they
// cannot see the particle noise all (20 kpc long) slits share.
TEST_CASE("coverage: the default error bar covers Omega_b as often as it claims", "[.][science][coverage]") {
  struct Count {
    int n = 0, in1 = 0, in2 = 0;
    void add(double dev, std::optional<double> err) {
      if (!err) return;
      ++n;
      in1 += dev < *err;
      in2 += dev < 2.0 * *err;
    }
    double f1() const { return n ? double(in1) / n : 0.0; }
    double f2() const { return n ? double(in2) / n : 0.0; }
  };
  for (const std::string method : {"tw_average", "tw_fit"}) {
    Count adopted, scatter, jackknife;
    int flagged = 0;
    for (const unsigned long long seed : {1ull, 2ull, 3ull, 4ull, 5ull, 6ull}) {
      SampleKey k;
      k.seed = seed;
      for (const auto& [phi, incl] : coverage_views()) {
        const twcore::TwResult r = measure_with_particle_errors(particles(k), view(phi, incl), paper_tw(phi));
        const twcore::MethodResult* m = r.method(method);
        REQUIRE(m);
        REQUIRE(m->omega_p);
        const double dev = std::fabs(*m->omega_p - omega_b);
        adopted.add(dev, m->omega_err);
        scatter.add(dev, m->omega_err_scatter);
        jackknife.add(dev, m->omega_err_jackknife);
        CHECK(m->omega_err_method == "particle_jackknife");
        // Favourable views of a model obeying continuity: nothing to flag.
        // A view with a single slit pair says so: a note when the profile
        // drift tests it, else a flag (that reason only).
        if (m->n_pairs < 2 && !m->omega_p_bar_end) {
          REQUIRE(m->reason.entries().size() == 1);
          CHECK(m->reason.has(twcore::Reason::one_pair));
        } else if (m->n_pairs < 2 && m->status == twcore::TwStatus::ok) {
          CHECK(m->notes.has(twcore::Reason::one_pair));
        } else if (m->status != twcore::TwStatus::ok) {
          ++flagged;
          report("coverage %s seed %llu phi %.0f i %.0f flagged: %s", method.c_str(), seed, phi, incl,
                 m->reason.text().c_str());
        }
        report("coverage %s seed %llu phi %.0f i %.0f: Omega_p %.3f +- %.3f (%s), dev/err %.2f, n_pairs %d",
               method.c_str(), seed, phi, incl, *m->omega_p, m->omega_err.value_or(0.0),
               m->omega_err_method.c_str(), dev / m->omega_err.value_or(1.0), m->n_pairs);
      }
    }
    report(
        "coverage %s: %d cases; default (particle jackknife) within 1 sigma %.3f, 2 sigma %.3f; slit scatter "
        "%.3f / %.3f; pair jackknife %.3f / %.3f; flagged %d",
        method.c_str(), adopted.n, adopted.f1(), adopted.f2(), scatter.f1(), scatter.f2(), jackknife.f1(),
        jackknife.f2(), flagged);
    CHECK(adopted.n == 72);
    CHECK(adopted.f1() >= 0.55);
    CHECK(adopted.f1() <= 0.80);
    CHECK(adopted.f2() >= 0.90);
    CHECK(flagged == 0);
  }
}

// A view with exactly two inner slits (one pair): with Vsys fitted the two
// slits are forced to agree, so their scatter says nothing (the old 3e-12).
// phi_bar = 20, i = 68 (inside the paper's favourable range): the bar
// projects to 1.04 kpc, one 1.2" pair. The default error bar must not be
// below the particle bootstrap's (40 draws, each re-projected on the fine
// grid) by more than a factor 3 (the acceptance); it is the same noise
// estimated two ways, so they agree to the bootstrap's ~11% precision plus
// the jackknife's ~18%.
TEST_CASE("two inner slits: omega_err is the particle noise, not the forced agreement of two slits",
          "[.][science][coverage]") {
  const double phi = 20.0, incl = 68.0;
  const twcore::TwResult r =
      measure_with_particle_errors(particles(), view(phi, incl), paper_tw(phi), paper_observation(), 40);
  int inner = 0;
  for (const auto& s : r.slits) inner += s.inner;
  REQUIRE(inner == 2);
  for (const std::string method : {"tw_average", "tw_fit"}) {
    const twcore::MethodResult* m = r.method(method);
    REQUIRE(m->omega_p);
    REQUIRE(m->omega_err);
    REQUIRE(m->omega_err_particle_bootstrap);
    REQUIRE(m->omega_err_particle_jackknife);
    const double deflt = *m->omega_err_particle_jackknife, boot = *m->omega_err_particle_bootstrap;
    report(
        "two slits %s: Omega_p %.3f (error %+.3f), default omega_err (particle jackknife) %.4f, particle "
        "bootstrap %.4f, slit scatter %.3g",
        method.c_str(), *m->omega_p, *m->omega_p - omega_b, deflt, boot, m->omega_err_scatter.value_or(-1.0));
    CHECK(m->n_pairs == 1);
    CHECK(deflt > boot / 3.0);
    CHECK(deflt < 3.0 * boot);
    // Bootstrap draws, when asked for, win over the jackknife in the automatic choice.
    CHECK(m->omega_err_method == "particle_bootstrap");
    CHECK(*m->omega_err == boot);
    // TW averaging: the two slits agree to rounding, which is no error bar.
    if (method == "tw_average") CHECK(m->omega_err_scatter.value_or(0.0) < 1e-6 * *m->omega_p);
  }
}

// Linear resampling (issue 28; docs/TW_METHOD.md, "Linear resampling"): the
// default jackknife takes each replica's slit sums with the nominal view's
// slits, mask, inner slits and Xc held; the re-observed jackknife
// (tw.uncertainty.resampling: reobserve) measures every replica in full.
// On the 72 cases of the coverage check, per view and method, the linear
// omega_err must be within 5% of the re-observed one in the median and
// within 15% at worst (the acceptance), and the coverage of each
// must differ by less than the standard error of a fraction over 72 cases,
// sqrt(p (1 - p) / 72).
TEST_CASE("linear resampling: the error bars of the re-observed jackknife", "[.][science][coverage][linear]") {
  struct Coverage {
    int n = 0, in1 = 0, in2 = 0;
    void add(double dev, double err) {
      ++n;
      in1 += dev < err;
      in2 += dev < 2.0 * err;
    }
    double f(int in) const { return double(in) / n; }
  };
  const std::vector<std::string> methods = {"tw_average", "tw_fit"};
  std::vector<std::vector<double>> rel(methods.size());
  std::vector<Coverage> lin(methods.size()), reo(methods.size());
  for (const unsigned long long seed : {1ull, 2ull, 3ull, 4ull, 5ull, 6ull}) {
    SampleKey k;
    k.seed = seed;
    for (const auto& [phi, incl] : coverage_views()) {
      twcore::TwOptions t = paper_tw(phi);
      const twcore::TwResult a = measure_with_particle_errors(particles(k), view(phi, incl), t);
      t.uncertainty.resampling = twcore::ParticleResampling::reobserve;
      const twcore::TwResult b = measure_with_particle_errors(particles(k), view(phi, incl), t);
      for (std::size_t j = 0; j < methods.size(); ++j) {
        const twcore::MethodResult* ma = a.method(methods[j]);
        const twcore::MethodResult* mb = b.method(methods[j]);
        REQUIRE(ma);
        REQUIRE(mb);
        REQUIRE(ma->omega_err);
        REQUIRE(mb->omega_err);
        CHECK(*ma->omega_p == *mb->omega_p);  // the nominal measurement is the same
        CHECK(ma->status == mb->status);
        const double dev = std::fabs(*ma->omega_p - omega_b);
        lin[j].add(dev, *ma->omega_err);
        reo[j].add(dev, *mb->omega_err);
        rel[j].push_back(std::fabs(*ma->omega_err / *mb->omega_err - 1.0));
        report("linear %s seed %llu phi %.0f i %.0f: omega_err %.4f (linear) / %.4f (reobserve), ratio %.4f",
               methods[j].c_str(), seed, phi, incl, *ma->omega_err, *mb->omega_err,
               *ma->omega_err / *mb->omega_err);
      }
    }
  }
  for (std::size_t j = 0; j < methods.size(); ++j) {
    const double med = median(rel[j]), worst = *std::max_element(rel[j].begin(), rel[j].end());
    const Coverage& r = reo[j];
    const Coverage& l = lin[j];
    const double p1 = r.f(r.in1), p2 = r.f(r.in2);
    const double se1 = std::sqrt(p1 * (1.0 - p1) / r.n), se2 = std::sqrt(p2 * (1.0 - p2) / r.n);
    report(
        "linear %s: %d views, |omega_err ratio - 1| median %.4f, max %.4f; coverage 1 sigma %.3f (linear) / "
        "%.3f (reobserve, SE %.3f), 2 sigma %.3f / %.3f (SE %.3f)",
        methods[j].c_str(), r.n, med, worst, l.f(l.in1), p1, se1, l.f(l.in2), p2, se2);
    CHECK(r.n == 72);
    CHECK(med < 0.05);
    CHECK(worst < 0.15);
    CHECK(std::fabs(l.f(l.in1) - p1) <= se1);
    CHECK(std::fabs(l.f(l.in2) - p2) <= se2);
  }
}
