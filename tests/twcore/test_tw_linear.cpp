// Linear resampling (docs/TW_METHOD.md, "Linear resampling"): replicas
// handed in as their slit sums (twcore::Resampling::sums) and the map noise
// propagated to first order through the slits' sums.
#include <catch2/catch.hpp>
#include <cmath>

#include "analytic_bar_maps.hpp"
#include "twcore/tw_method.hpp"

using Catch::Matchers::WithinRel;
using namespace twcore;

namespace {

// Replica k: the maps with velocities scaled by 1 + eps (k - (K - 1)/2)
// (a stand-in for particle noise that leaves the light, hence every
// nonlinear step, unchanged).
MapSet scaled(const MapSet& maps, int k, int k_replicas, double eps) {
  MapSet m = maps;
  m.flux_err.reset();
  m.velocity_err.reset();
  const double f = 1.0 + eps * (k - 0.5 * (k_replicas - 1));
  for (std::size_t i = 0; i < m.velocity.size(); ++i) m.velocity.data()[i] *= f;
  return m;
}

Resampling reobserved(const MapSet& maps, int k_replicas, double eps) {
  return {ErrorMethod::particle_jackknife, [maps, k_replicas, eps](const TwOptions& core) {
            std::vector<TwResult> out;
            for (int k = 0; k < k_replicas; ++k) out.push_back(measure_tw_core(scaled(maps, k, k_replicas, eps), core));
            return out;
          }};
}

Resampling linear(const MapSet& maps, int k_replicas, double eps) {
  Resampling r;
  r.sums = [maps, k_replicas, eps](std::span<const Slit> slits, double bar_end_kpc) {
    std::vector<ReplicaSums> out;
    for (int k = 0; k < k_replicas; ++k) {
      const MapSet m = scaled(maps, k, k_replicas, eps);
      ReplicaSums s;
      for (const Slit& sl : slits) {
        s.full.push_back(slit_sums(sl, m));
        if (bar_end_kpc > 0.0) s.bar_end.push_back(slit_sums(sl, m, bar_end_kpc));
      }
      out.push_back(std::move(s));
    }
    return out;
  };
  return r;
}

}  // namespace

// With nothing nonlinear moved by the replicas, holding the nominal steps
// changes nothing: the linear replicas give the re-observed spreads, per
// variant, per slit and for the drift, to rounding.
TEST_CASE("linear replicas: the re-observed jackknife where the light does not change", "[tw][linear]") {
  const MapSet maps = tw_test::bar_maps(45.0, 45.0);
  TwOptions o;
  o.phi_bar_deg = 45.0;
  const std::vector<Resampling> a = {linear(maps, 8, 0.01)}, b = {reobserved(maps, 8, 0.01)};
  const TwResult ra = measure_tw(maps, o, a), rb = measure_tw(maps, o, b);
  for (const TwVariant v : {TwVariant::tw_average, TwVariant::tw_fit}) {
    const MethodResult* ma = ra.method(v);
    const MethodResult* mb = rb.method(v);
    REQUIRE(ma->omega_err_particle_jackknife);
    REQUIRE(mb->omega_err_particle_jackknife);
    CHECK(*ma->omega_err_particle_jackknife > 0.0);
    // Rounding only: the same sums, in another order of operations.
    CHECK_THAT(*ma->omega_err_particle_jackknife, WithinRel(*mb->omega_err_particle_jackknife, 1e-9));
    CHECK(ma->omega_err_method == mb->omega_err_method);
    REQUIRE(ma->drift_err.has_value() == mb->drift_err.has_value());
    if (ma->drift_err) CHECK_THAT(*ma->drift_err, WithinRel(*mb->drift_err, 1e-6));
  }
  REQUIRE(ra.slits.size() == rb.slits.size());
  for (std::size_t k = 0; k < ra.slits.size(); ++k) {
    REQUIRE(ra.slits[k].omega_err.has_value() == rb.slits[k].omega_err.has_value());
    if (ra.slits[k].omega_err) CHECK_THAT(*ra.slits[k].omega_err, WithinRel(*rb.slits[k].omega_err, 1e-9));
  }
}

// The first-order map noise against the Monte Carlo's draws of the same
// noise (1000 draws: the draws' own relative precision is 1/sqrt(2 x 999) =
// 2.2%, so 3 of it, 7%, bounds the difference where first order holds; the
// light centre, held in the linear one, moves little at this noise).
TEST_CASE("linear map noise: the Monte Carlo's spread to first order", "[tw][linear]") {
  MapSet maps = tw_test::bar_maps(45.0, 45.0);
  maps.flux_err = Image(maps.nx(), maps.ny(), 2.0e-3 * maps.flux(maps.nx() / 2, maps.ny() / 2));
  maps.velocity_err = Image(maps.nx(), maps.ny(), 5.0);
  TwOptions o;
  o.phi_bar_deg = 45.0;
  const std::vector<Resampling> lin = {linear(maps, 4, 0.01)};
  const TwResult ra = measure_tw(maps, o, lin);
  o.uncertainty.n_monte_carlo = 1000;
  const TwResult rb = measure_tw(maps, o);
  for (const TwVariant v : {TwVariant::tw_average, TwVariant::tw_fit}) {
    const MethodResult* ma = ra.method(v);
    const MethodResult* mb = rb.method(v);
    REQUIRE(ma->omega_err_monte_carlo);
    REQUIRE(mb->omega_err_monte_carlo);
    INFO(to_string(v) << ": first order " << *ma->omega_err_monte_carlo << ", 1000 draws "
                      << *mb->omega_err_monte_carlo);
    CHECK_THAT(*ma->omega_err_monte_carlo, WithinRel(*mb->omega_err_monte_carlo, 0.07));
    CHECK(ma->omega_err_method.find("+propagated") != std::string::npos);
  }
}
