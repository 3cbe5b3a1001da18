// What the caller's re-observations of the source (twcore::Resampling) do to
// the per-slit errors and the flags (docs/TW_METHOD.md, "Consistency" and
// "Thin-disk check"): particle noise in quadrature with the map noise, the
// thin-disk check, and views with a single slit pair.
#include <catch2/catch.hpp>
#include <cmath>

#include "analytic_bar_maps.hpp"
#include "twcore/tw_method.hpp"

using Catch::Matchers::WithinRel;
using namespace twcore;

namespace {

// Exact maps with uniform error maps: the slits' omega_err is the propagated
// map noise.
MapSet noisy_maps() {
  MapSet maps = tw_test::bar_maps(45.0, 45.0);
  maps.flux_err = Image(maps.nx(), maps.ny(), 1.0e-3 * maps.flux(maps.nx() / 2, maps.ny() / 2));
  maps.velocity_err = Image(maps.nx(), maps.ny(), 2.0);
  return maps;
}

// K replicas whose velocities are scaled by 1 + eps_k: a stand-in for
// particle noise whose per-slit spread is known to be non-zero.
Resampling scaled_replicas(const MapSet& maps, int k_replicas, double eps) {
  return {ErrorMethod::particle_jackknife, [maps, k_replicas, eps](const TwOptions& core) {
            std::vector<TwResult> out;
            for (int k = 0; k < k_replicas; ++k) {
              MapSet m = maps;
              m.flux_err.reset();
              m.velocity_err.reset();
              const double f = 1.0 + eps * (k - 0.5 * (k_replicas - 1));
              for (std::size_t i = 0; i < m.velocity.size(); ++i) m.velocity.data()[i] *= f;
              out.push_back(measure_tw_core(m, core));
            }
            return out;
          }};
}

// The thin-disk re-observation: the same maps with V scaled by `f` (an
// Omega_p shifted by f - 1 against the nominal view).
Resampling thin_view(const MapSet& maps, double f) {
  return {ErrorMethod::none,
          [maps, f](const TwOptions& core) {
            MapSet m = maps;
            for (std::size_t i = 0; i < m.velocity.size(); ++i) m.velocity.data()[i] *= f;
            return std::vector<TwResult>{measure_tw_core(m, core)};
          },
          true};
}

TwOptions no_monte_carlo() {
  TwOptions o;
  o.uncertainty.n_monte_carlo = 0;
  return o;
}

}  // namespace

TEST_CASE("a particle resampling's per-slit spread adds in quadrature to the map noise",
          "[tw][uncertainty][resampling]") {
  const MapSet maps = noisy_maps();
  const TwOptions o = no_monte_carlo();
  const TwResult map_only = measure_tw(maps, o);
  const std::vector<Resampling> rs = {scaled_replicas(maps, 8, 0.01)};
  const TwResult both = measure_tw(maps, o, rs);
  // The replicas alone: the spread of each slit's Omega_p and denominator.
  const std::vector<TwResult> reps = rs[0].replicas(o);
  int checked = 0;
  for (std::size_t k = 0; k < both.slits.size(); ++k) {
    const SlitResult& s = both.slits[k];
    const SlitResult& m = map_only.slits[k];
    if (!s.omega_err || !m.omega_err) continue;
    std::vector<double> om;
    for (const TwResult& t : reps) om.push_back(*t.slits[k].omega_p);
    double mean = 0.0, ss = 0.0;
    for (const double v : om) mean += v;
    mean /= om.size();
    for (const double v : om) ss += (v - mean) * (v - mean);
    const double jack = std::sqrt(ss * (om.size() - 1.0) / om.size());  // delete-a-group jackknife
    // Relative 1e-12: the same sums in the same order, one hypot.
    CHECK_THAT(*s.omega_err, WithinRel(std::hypot(*m.omega_err, jack), 1e-12));
    CHECK(s.omega_err_adds_map_noise);
    CHECK(s.omega_err_method == ErrorMethod::particle_jackknife);
    REQUIRE(s.den_err);
    CHECK(*s.den_err >= *m.den_err);
    ++checked;
  }
  CHECK(checked >= 4);
  // A second particle resampling measures the same noise: it adds its own
  // method error bar but nothing more to the slits.
  const std::vector<Resampling> twice = {rs[0], {ErrorMethod::particle_bootstrap, rs[0].replicas}};
  const TwResult again = measure_tw(maps, o, twice);
  for (std::size_t k = 0; k < both.slits.size(); ++k)
    if (both.slits[k].omega_err) CHECK(*again.slits[k].omega_err == *both.slits[k].omega_err);
  CHECK(again.method("tw_average")->omega_err_particle_bootstrap);
}

TEST_CASE("the thin-disk check flags a shift beyond omega_err, notes a smaller one, ignores < 2%",
          "[tw][uncertainty][thin_disk]") {
  const MapSet maps = tw_test::bar_maps(45.0, 45.0);
  const TwOptions o = no_monte_carlo();
  // Particle noise of ~1% of Omega_p: 8 replicas with V scaled 0.99..1.01.
  const Resampling noise = scaled_replicas(maps, 8, 0.003);
  const double omega = *measure_tw(maps, o).method("tw_average")->omega_p;

  SECTION("a shift of 10%: flagged and widened by it") {
    const TwResult r = measure_tw(maps, o, std::vector<Resampling>{noise, thin_view(maps, 0.9)});
    const MethodResult* m = r.method("tw_average");
    REQUIRE(m->omega_p_thin_disk);
    // The thin view's V is 0.9 times the nominal: its Omega_p too (TW is linear in V).
    CHECK_THAT(*m->omega_p_thin_disk, WithinRel(0.9 * omega, 1e-9));
    CHECK(m->status == TwStatus::flagged);
    CHECK(m->reason.text().find("thin-disk check") != std::string::npos);
    CHECK(m->omega_err_method.find("+thin_disk") != std::string::npos);
    REQUIRE(m->omega_err_noise);
    CHECK_THAT(*m->omega_err, WithinRel(std::hypot(*m->omega_err_noise, 0.1 * omega), 1e-9));
    // Omega_p itself never moves.
    CHECK(*m->omega_p == omega);
  }
  SECTION("a shift of 3% within a wide error bar: a note, status and error bar unchanged") {
    const Resampling wide = scaled_replicas(maps, 8, 0.02);
    const TwResult base = measure_tw(maps, o, std::vector<Resampling>{wide});
    const TwResult r = measure_tw(maps, o, std::vector<Resampling>{wide, thin_view(maps, 0.97)});
    const MethodResult* m = r.method("tw_average");
    REQUIRE(*m->omega_err_noise > 0.03 * omega);
    CHECK(m->status == base.method("tw_average")->status);
    CHECK(m->omega_err == base.method("tw_average")->omega_err);
    CHECK(m->reason.text().find("thin-disk check") == std::string::npos);
    CHECK(m->notes.text().find("thin-disk check") != std::string::npos);
  }
  SECTION("a shift below 2%: nothing said") {
    const TwResult r = measure_tw(maps, o, std::vector<Resampling>{noise, thin_view(maps, 0.99)});
    const MethodResult* m = r.method("tw_average");
    CHECK_FALSE(m->reason.has(Reason::thin_disk));
    CHECK_FALSE(m->notes.has(Reason::thin_disk));
  }
  SECTION("a shift of 3.5% beyond the noise but within the 5% flag tolerance: widened, noted, not flagged") {
    const TwResult base = measure_tw(maps, o, std::vector<Resampling>{noise});
    const TwResult r = measure_tw(maps, o, std::vector<Resampling>{noise, thin_view(maps, 0.965)});
    const MethodResult* m = r.method("tw_average");
    REQUIRE(*m->omega_err_noise < 0.035 * omega);
    CHECK(m->status == base.method("tw_average")->status);
    CHECK(m->reason == base.method("tw_average")->reason);
    CHECK(m->notes.has(Reason::thin_disk));
    CHECK(m->omega_err_method.find("+thin_disk") != std::string::npos);
    CHECK_THAT(*m->omega_err, WithinRel(std::hypot(*m->omega_err_noise, 0.035 * omega), 1e-6));
    // A tolerance below the shift flags it.
    TwOptions strict = o;
    strict.uncertainty.flag_tolerance = 0.02;
    const TwResult flagged = measure_tw(maps, strict, std::vector<Resampling>{noise, thin_view(maps, 0.965)});
    const MethodResult* f = flagged.method("tw_average");
    CHECK(f->status == TwStatus::flagged);
    CHECK(f->reason.has(Reason::thin_disk));
    CHECK(*f->omega_err == *m->omega_err);
  }
}

TEST_CASE("one slit pair: a note when the profile drift tests it, else flagged whatever the error bar's source",
          "[tw][uncertainty][pairs]") {
  const MapSet maps = tw_test::bar_maps(45.0, 45.0);
  TwOptions o = no_monte_carlo();
  o.slits = SlitSelection::list;
  o.slit_offsets_arcsec = {2.0, -2.0};
  const std::vector<Resampling> rs = {scaled_replicas(maps, 8, 0.003)};
  // The slits run beyond 1.2 a_bar: the drift between full and cut slits is
  // the pair's consistency test.
  const TwResult tested = measure_tw(maps, o, rs);
  // No bar length, so no cut slits: the pair has no test at all.
  o.bar_half_length_kpc = 0.0;
  const TwResult untested = measure_tw(maps, o, rs);
  for (const char* name : {"tw_average", "tw_fit"}) {
    const MethodResult* m = tested.method(name);
    REQUIRE(m->omega_p);
    REQUIRE(m->omega_p_bar_end);
    CHECK(m->n_pairs == 1);
    CHECK(m->omega_err_method == "particle_jackknife");
    CHECK(m->status == TwStatus::ok);
    CHECK(m->notes.has(Reason::one_pair));
    CHECK(!m->reason.has(Reason::one_pair));
    const MethodResult* u = untested.method(name);
    REQUIRE(u->omega_p);
    CHECK(!u->omega_p_bar_end);
    CHECK(u->omega_err_method == "particle_jackknife");
    CHECK(u->status == TwStatus::flagged);
    CHECK(u->reason.has(Reason::one_pair));
    CHECK(u->reason.text().find("fewer than two independent slit pairs (1)") != std::string::npos);
  }
  // Two pairs: not this reason.
  o.slit_offsets_arcsec = {2.0, -2.0, 4.0, -4.0};
  const TwResult two = measure_tw(maps, o, rs);
  CHECK(!two.method("tw_average")->reason.has(Reason::one_pair));
  CHECK(!two.method("tw_average")->notes.has(Reason::one_pair));
}

TEST_CASE("tw_fit's status, reason and error bar do not depend on the Xc/Vsys mode",
          "[tw][uncertainty][xc_vsys]") {
  // Noisy maps: the slits' Omega_p (and so their flags) move with Xc and
  // Vsys, the fitted slope and its checks must not.
  MapSet maps = noisy_maps();
  for (std::size_t i = 0; i < maps.velocity.size(); ++i)
    maps.velocity.data()[i] += 3.0 * std::sin(0.37 * static_cast<double>(i));  // deterministic "noise"
  const std::vector<Resampling> rs = {scaled_replicas(maps, 8, 0.003)};
  std::vector<TwResult> by_mode;
  for (const XcVsysMode mode : {XcVsysMode::light, XcVsysMode::paper_box, XcVsysMode::fixed}) {
    TwOptions o = no_monte_carlo();
    o.xc_vsys.mode = mode;
    o.xc_vsys.xc_pc = 150.0;  // fixed: a centre 150 pc off, Vsys 5 km/s off
    o.xc_vsys.vsys_kms = 5.0;
    by_mode.push_back(measure_tw(maps, o, rs));
  }
  const MethodResult* ref = by_mode[0].method("tw_fit");
  REQUIRE(ref->omega_p);
  REQUIRE(ref->omega_err);
  for (const TwResult& r : by_mode) {
    const MethodResult* m = r.method("tw_fit");
    CHECK(m->status == ref->status);
    CHECK(m->reason == ref->reason);
    // The slope is invariant under (<X>, <V>) -> (<X> - Xc, <V> - Vsys):
    // equal to rounding (the sums are taken about different points).
    CHECK_THAT(*m->omega_p, WithinRel(*ref->omega_p, 1e-9));
    CHECK_THAT(*m->omega_err, WithinRel(*ref->omega_err, 1e-6));
    CHECK(m->omega_err_method == ref->omega_err_method);
  }
}
