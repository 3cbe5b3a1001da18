// Voronoi binning (mock/voronoi.hpp): the acceptance properties of
// Cappellari & Copin (2003) binning on exponential-disk S/N maps.
#include <omp.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstddef>
#include <map>
#include <numeric>
#include <set>
#include <vector>

#include "mock/voronoi.hpp"
#include "twcore/error.hpp"

namespace {

// Poisson-like exponential disk: signal in counts, noise = sqrt(signal).
mock::SignalNoise exp_disk(int n, double central_counts, double scale_pix) {
  mock::SignalNoise sn;
  const double c = 0.5 * (n - 1);
  for (int iy = 0; iy < n; ++iy) {
    for (int ix = 0; ix < n; ++ix) {
      const double s = central_counts * std::exp(-std::hypot(ix - c, iy - c) / scale_pix);
      sn.signal.push_back(s);
      sn.noise.push_back(std::sqrt(s));
    }
  }
  return sn;
}

// Recomputes each bin's S/N from the bin ids alone.
std::map<int, double> bin_sn(const mock::VoronoiResult& r, const mock::SignalNoise& sn) {
  std::map<int, double> s, n2;
  for (std::size_t i = 0; i < r.bin_id.size(); ++i) {
    if (r.bin_id[i] < 0) continue;
    s[r.bin_id[i]] += sn.signal[i];
    n2[r.bin_id[i]] += sn.noise[i] * sn.noise[i];
  }
  std::map<int, double> out;
  for (const auto& [b, v] : s) out[b] = v / std::sqrt(n2[b]);
  return out;
}

// Number of 4-connected pieces of each bin, by flood fill.
std::map<int, int> pieces_per_bin(const std::vector<int>& id, int nx, int ny) {
  std::vector<int> seen(id.size(), 0);
  std::map<int, int> pieces;
  for (int start = 0; start < nx * ny; ++start) {
    if (id[static_cast<std::size_t>(start)] < 0 || seen[static_cast<std::size_t>(start)]) continue;
    const int b = id[static_cast<std::size_t>(start)];
    ++pieces[b];
    std::vector<int> stack{start};
    seen[static_cast<std::size_t>(start)] = 1;
    while (!stack.empty()) {
      const int p = stack.back();
      stack.pop_back();
      const int ix = p % nx, iy = p / nx;
      const int nb[4][2] = {{ix - 1, iy}, {ix + 1, iy}, {ix, iy - 1}, {ix, iy + 1}};
      for (const auto& q : nb) {
        if (q[0] < 0 || q[0] >= nx || q[1] < 0 || q[1] >= ny) continue;
        const int k = q[1] * nx + q[0];
        if (!seen[static_cast<std::size_t>(k)] && id[static_cast<std::size_t>(k)] == b) {
          seen[static_cast<std::size_t>(k)] = 1;
          stack.push_back(k);
        }
      }
    }
  }
  return pieces;
}

void check_properties(const mock::VoronoiResult& r, const mock::SignalNoise& sn, int nx, int ny,
                      double target) {
  const auto sn_of = bin_sn(r, sn);
  REQUIRE(static_cast<int>(sn_of.size()) == r.n_bins());  // every id 0..n-1 is used
  const std::vector<int> flagged = r.flagged_bins();
  const std::set<int> flagged_set(flagged.begin(), flagged.end());
  for (const auto& [b, value] : sn_of) {
    // The bin's own bookkeeping agrees with a recount (sums of the same
    // doubles in another order: rounding only).
    REQUIRE_THAT(r.bins[static_cast<std::size_t>(b)].sn, Catch::Matchers::WithinRel(value, 1e-10));
    if (value < target) REQUIRE(flagged_set.count(b) == 1);
    if (value >= target) REQUIRE(flagged_set.count(b) == 0);
  }
  for (const auto& [b, n] : pieces_per_bin(r.bin_id, nx, ny)) {
    INFO("bin " << b);
    REQUIRE(n == 1);
  }
}

}  // namespace

TEST_CASE("Voronoi bins reach the target or are flagged, and are connected", "[voronoi][property]") {
  const int n = 61;
  const auto sn = exp_disk(n, 900.0, 8.0);
  for (const auto method :
       {mock::VoronoiMethod::accretion, mock::VoronoiMethod::cvt, mock::VoronoiMethod::wvt}) {
    mock::VoronoiOptions opt;
    opt.target_sn = 60.0;
    opt.method = method;
    const auto r = mock::voronoi_bin(n, n, sn, {}, opt);
    INFO("method " << static_cast<int>(method) << ", " << r.n_bins() << " bins, " << r.n_iterations
                   << " iterations");
    check_properties(r, sn, n, n, opt.target_sn);
    for (const int id : r.bin_id) REQUIRE(id >= 0);  // every spaxel has noise > 0
    // A few hundred bins for this map (total S/N^2 / target^2 ~ 2 pi h^2 900 / 3600 ~ 100).
    REQUIRE(r.n_bins() > 50);
    REQUIRE(r.n_bins() < 400);
    // CC03 report an S/N scatter of a few per cent after the CVT; failed
    // bins (< 0.8 target) should be rare outside the faint edge.
    std::size_t failed = 0;
    double rms = 0.0;
    for (const auto& b : r.bins) {
      if (b.flag == mock::BinFlag::failed) ++failed;
      rms += (b.sn / opt.target_sn - 1.0) * (b.sn / opt.target_sn - 1.0);
    }
    rms = std::sqrt(rms / r.n_bins());
    INFO("rms S/N scatter " << rms << ", failed " << failed);
    CHECK(failed <= r.bins.size() / 10);
    if (method != mock::VoronoiMethod::accretion) CHECK(rms < 0.15);
    if (method != mock::VoronoiMethod::accretion) CHECK(r.converged);
  }
}

TEST_CASE("Voronoi bin count falls as the target rises", "[voronoi][property]") {
  const int n = 61;
  const auto sn = exp_disk(n, 900.0, 8.0);
  // With Poisson noise a bin's (S/N)^2 is the sum of its pixels' (S/N)^2, so
  // n_bins ~ sum(S/N)^2 / target^2 when bins sit at the target (CC03's
  // "equal mass" CVT); the tessellation's S/N scatter of ~10 % and the
  // discreteness of small bins allow 25 % either way.
  double total_sn2 = 0.0;
  for (std::size_t i = 0; i < sn.signal.size(); ++i)
    total_sn2 += sn.signal[i] / (sn.noise[i] * sn.noise[i]) * sn.signal[i];
  int previous = n * n + 1;
  for (const double target : {15.0, 30.0, 60.0, 120.0}) {
    mock::VoronoiOptions opt;
    opt.target_sn = target;
    const auto r = mock::voronoi_bin(n, n, sn, {}, opt);
    const double expected = total_sn2 / (target * target);
    INFO("target " << target << ": " << r.n_bins() << " bins, sum(S/N)^2 / target^2 = " << expected);
    REQUIRE(r.n_bins() < previous);
    REQUIRE(r.n_bins() > 0.75 * expected);
    REQUIRE(r.n_bins() < 1.25 * expected);
    previous = r.n_bins();
  }
}

TEST_CASE("Voronoi binning does not depend on the thread count", "[voronoi][differential]") {
  const int n = 81;
  const auto sn = exp_disk(n, 400.0, 10.0);
  for (const auto method : {mock::VoronoiMethod::cvt, mock::VoronoiMethod::wvt}) {
    mock::VoronoiOptions opt;
    opt.target_sn = 40.0;
    opt.method = method;
    const int saved = omp_get_max_threads();
    omp_set_num_threads(1);
    const auto serial = mock::voronoi_bin(n, n, sn, {}, opt);
    omp_set_num_threads(2);
    const auto threaded = mock::voronoi_bin(n, n, sn, {}, opt);
    omp_set_num_threads(saved);
    REQUIRE(serial.n_bins() == threaded.n_bins());
    REQUIRE(serial.bin_id == threaded.bin_id);
  }
}

TEST_CASE("A target below every spaxel's S/N gives one bin per spaxel", "[voronoi][analytic]") {
  const int n = 21;
  const auto sn = exp_disk(n, 900.0, 8.0);
  double min_sn = 1e300;
  for (std::size_t i = 0; i < sn.signal.size(); ++i) min_sn = std::min(min_sn, sn.signal[i] / sn.noise[i]);
  mock::VoronoiOptions opt;
  opt.target_sn = 0.99 * min_sn;
  const auto r = mock::voronoi_bin(n, n, sn, {}, opt);
  REQUIRE(r.n_bins() == n * n);
  for (const auto& b : r.bins) REQUIRE(b.n_spaxels == 1);
  REQUIRE(r.flagged_bins().empty());
}

TEST_CASE("Spaxels above the target are bins of their own", "[voronoi][property]") {
  const int n = 41;
  auto sn = exp_disk(n, 100.0, 6.0);
  // Bright compact sources: single spaxels with S/N 80, 90 > target 50.
  const std::vector<int> bright = {20 * n + 20, 10 * n + 30};
  sn.signal[static_cast<std::size_t>(bright[0])] = 6400.0;
  sn.noise[static_cast<std::size_t>(bright[0])] = 80.0;
  sn.signal[static_cast<std::size_t>(bright[1])] = 8100.0;
  sn.noise[static_cast<std::size_t>(bright[1])] = 90.0;
  for (const auto method : {mock::VoronoiMethod::cvt, mock::VoronoiMethod::wvt}) {
    mock::VoronoiOptions opt;
    opt.target_sn = 50.0;
    opt.method = method;
    const auto r = mock::voronoi_bin(n, n, sn, {}, opt);
    for (const int p : bright) {
      const int b = r.bin_id[static_cast<std::size_t>(p)];
      REQUIRE(r.bins[static_cast<std::size_t>(b)].n_spaxels == 1);
    }
    check_properties(r, sn, n, n, opt.target_sn);
  }
}

TEST_CASE("Masked and noiseless spaxels are not binned", "[voronoi][input]") {
  const int n = 31;
  auto sn = exp_disk(n, 400.0, 6.0);
  std::vector<std::uint8_t> mask(static_cast<std::size_t>(n * n), 1);
  // A masked column through the centre splits the disk in two.
  for (int iy = 0; iy < n; ++iy) mask[static_cast<std::size_t>(iy * n + 15)] = 0;
  sn.noise[3] = 0.0;
  sn.signal[3] = 0.0;
  mock::VoronoiOptions opt;
  opt.target_sn = 30.0;
  const auto r = mock::voronoi_bin(n, n, sn, mask, opt);
  for (int iy = 0; iy < n; ++iy) REQUIRE(r.bin_id[static_cast<std::size_t>(iy * n + 15)] == -1);
  REQUIRE(r.bin_id[3] == -1);
  check_properties(r, sn, n, n, opt.target_sn);
}

TEST_CASE("Too little S/N anywhere gives flagged bins, not an error", "[voronoi][input]") {
  const int n = 11;
  const auto sn = exp_disk(n, 4.0, 3.0);  // total S/N ~ 12
  mock::VoronoiOptions opt;
  opt.target_sn = 1000.0;
  const auto r = mock::voronoi_bin(n, n, sn, {}, opt);
  REQUIRE(r.n_bins() == 1);  // the one connected region
  REQUIRE(r.bins[0].flag == mock::BinFlag::failed);
  REQUIRE(r.flagged_bins() == std::vector<int>{0});
}

TEST_CASE("Voronoi options are validated with the key and value", "[voronoi][input]") {
  mock::VoronoiOptions opt;
  opt.target_sn = -1.0;
  REQUIRE_THROWS_MATCHES(
      opt.validate("observation.binning"), twcore::ConfigError,
      Catch::Matchers::Message("observation.binning.target_sn = -1.000000: must be a finite number > 0"));
  opt.target_sn = 10.0;
  opt.success_fraction = 1.5;
  REQUIRE_THROWS_AS(opt.validate("b"), twcore::ConfigError);
  const auto sn = exp_disk(5, 4.0, 3.0);
  opt.success_fraction = 0.8;
  REQUIRE_THROWS_AS(mock::voronoi_bin(6, 5, sn, {}, opt), twcore::InputError);
}

TEST_CASE("Binning maps conserves flux and momentum per bin and makes every map constant over a bin",
          "[voronoi][property]") {
  const int n = 41;
  twcore::MapSet maps;
  maps.flux = twcore::Image(n, n);
  maps.velocity = twcore::Image(n, n);
  maps.dispersion = twcore::Image(n, n);
  maps.flux_err = twcore::Image(n, n);
  maps.velocity_err = twcore::Image(n, n);
  maps.flux_unit = mock::flux_unit_nanomaggy;
  // A 3-channel LOSVD whose spectra differ from spaxel to spaxel.
  twcore::LosvdCube cube;
  cube.nx = cube.ny = n;
  cube.nchan = 3;
  cube.data.assign(static_cast<std::size_t>(n) * n * 3, 0.0);
  const double c = 0.5 * (n - 1);
  for (int iy = 0; iy < n; ++iy) {
    for (int ix = 0; ix < n; ++ix) {
      const double r = std::hypot(ix - c, iy - c);
      maps.flux(ix, iy) = 2.0 * std::exp(-r / 6.0);
      maps.velocity(ix, iy) = 200.0 * std::tanh((ix - c) / 4.0);
      maps.dispersion.value()(ix, iy) = 50.0 + 0.5 * r;
      maps.flux_err.value()(ix, iy) = 0.01 + 0.02 * maps.flux(ix, iy);
      maps.velocity_err.value()(ix, iy) = 3.0 + 0.1 * r;
      for (int ic = 0; ic < 3; ++ic) cube(ix, iy, ic) = maps.flux(ix, iy) * (1.0 + ic * (ix - c) / n);
    }
  }
  maps.losvd = cube;
  // A few masked spaxels inside the disk: not binned, their values untouched.
  maps.mask.assign(maps.flux.size(), 1);
  for (const int ix : {18, 19, 25}) maps.mask[maps.flux.index(ix, 22)] = 0;
  mock::SignalNoise sn;
  for (const double f : maps.flux.values()) {
    sn.signal.push_back(1000.0 * f);
    sn.noise.push_back(std::sqrt(1000.0 * f));
  }
  const twcore::MapSet before = maps;
  mock::VoronoiOptions opt;
  opt.target_sn = 40.0;
  const auto r = mock::voronoi_bin_maps(maps, sn, opt);
  REQUIRE(maps.n_bins == r.n_bins());
  REQUIRE(maps.bin_id == r.bin_id);

  // The documented averages (mock/voronoi.hpp, apply_voronoi_bins), recounted
  // bin by bin from the unbinned maps. All fluxes are > 0, so the velocity
  // weight max(F, 0) is F.
  struct Sums {
    double n = 0, f = 0, fv = 0, fq = 0, e2 = 0, ve2 = 0;
    double spec[3] = {0, 0, 0};
  };
  std::map<int, Sums> sums;
  const auto& f0 = before.flux.values();
  const auto& v0 = before.velocity.values();
  for (std::size_t i = 0; i < maps.flux.size(); ++i) {
    if (r.bin_id[i] < 0) continue;
    Sums& b = sums[r.bin_id[i]];
    const double d = before.dispersion->values()[i], ve = f0[i] * before.velocity_err->values()[i];
    b.n += 1.0;
    b.f += f0[i];
    b.fv += f0[i] * v0[i];
    b.fq += f0[i] * (d * d + v0[i] * v0[i]);
    b.e2 += before.flux_err->values()[i] * before.flux_err->values()[i];
    b.ve2 += ve * ve;
    for (std::size_t ic = 0; ic < 3; ++ic) b.spec[ic] += before.losvd->data[ic * maps.flux.size() + i];
  }
  REQUIRE(static_cast<int>(sums.size()) == r.n_bins());
  REQUIRE(r.n_bins() < static_cast<int>(maps.flux.size()) / 4);  // the bins are many spaxels wide
  std::map<int, std::size_t> first;  // a spaxel of each bin: every other one must equal it
  int masked = 0;
  for (std::size_t i = 0; i < maps.flux.size(); ++i) {
    const int id = r.bin_id[i];
    if (id < 0) {
      // Unbinned (the masked spaxels): every map keeps its value.
      ++masked;
      CHECK(maps.flux.values()[i] == f0[i]);
      CHECK(maps.velocity.values()[i] == v0[i]);
      CHECK(maps.dispersion->values()[i] == before.dispersion->values()[i]);
      CHECK(maps.flux_err->values()[i] == before.flux_err->values()[i]);
      CHECK(maps.velocity_err->values()[i] == before.velocity_err->values()[i]);
      continue;
    }
    const auto [it, is_first] = first.emplace(id, i);
    const std::size_t j = it->second;
    // Constant within a bin: the binning writes one value to all its spaxels.
    if (!is_first) {
      REQUIRE(maps.flux.values()[i] == maps.flux.values()[j]);
      REQUIRE(maps.velocity.values()[i] == maps.velocity.values()[j]);
      REQUIRE(maps.dispersion->values()[i] == maps.dispersion->values()[j]);
      REQUIRE(maps.flux_err->values()[i] == maps.flux_err->values()[j]);
      REQUIRE(maps.velocity_err->values()[i] == maps.velocity_err->values()[j]);
      for (std::size_t ic = 0; ic < 3; ++ic)
        REQUIRE(maps.losvd->data[ic * maps.flux.size() + i] == maps.losvd->data[ic * maps.flux.size() + j]);
      continue;
    }
    // The values are the documented averages; the recount adds the same
    // doubles in the same spaxel order, so only the last division differs
    // in rounding (1e-12 relative covers it with room). The dispersion is the
    // root of sum F (d^2 + V^2) / sum F - V^2, which cancels up to
    // (200 / 50)^2 = 16 in relative precision: 1e-9 is far above that.
    const Sums& b = sums[id];
    const double v = b.fv / b.f;
    INFO("bin " << id << " of " << b.n << " spaxels");
    CHECK_THAT(maps.flux.values()[i], Catch::Matchers::WithinRel(b.f / b.n, 1e-12));
    CHECK_THAT(maps.velocity.values()[i], Catch::Matchers::WithinAbs(v, 1e-12 * 200.0));
    CHECK_THAT(maps.dispersion->values()[i], Catch::Matchers::WithinRel(std::sqrt(b.fq / b.f - v * v), 1e-9));
    CHECK_THAT(maps.flux_err->values()[i], Catch::Matchers::WithinRel(std::sqrt(b.e2) / b.n, 1e-12));
    CHECK_THAT(maps.velocity_err->values()[i], Catch::Matchers::WithinRel(std::sqrt(b.ve2) / b.f, 1e-12));
    for (std::size_t ic = 0; ic < 3; ++ic)
      CHECK_THAT(maps.losvd->data[ic * maps.flux.size() + i],
                 Catch::Matchers::WithinRel(b.spec[ic] / b.n, 1e-12));
    // Per bin, sum F and sum F V are conserved (n spaxels of the mean).
    CHECK_THAT(b.n * maps.flux.values()[i], Catch::Matchers::WithinRel(b.f, 1e-12));
    CHECK_THAT(b.n * maps.flux.values()[i] * maps.velocity.values()[i],
               Catch::Matchers::WithinAbs(b.fv, 1e-12 * 200.0 * b.f));
    // The dispersion includes the spread of V across the bin: it is at
    // least the smallest spaxel dispersion, 50 km/s.
    CHECK(maps.dispersion->values()[i] >= 50.0 - 1e-9);
  }
  CHECK(masked == 3);
}

TEST_CASE("Binning a noisy mock r-band image end to end", "[voronoi][photometry]") {
  // An exponential disk of 1e10 Msun-ish at 100 Mpc on 0.4" spaxels, SDSS
  // sky and Poisson noise (mock/photometry.hpp), then the observation's
  // binning step with each S/N definition.
  const int n = 81;
  twcore::MapSet base;
  base.flux = twcore::Image(n, n);
  base.velocity = twcore::Image(n, n);
  base.flux_unit = mock::flux_unit_msun;
  base.geometry.centre_x_pix = base.geometry.centre_y_pix = 0.5 * (n - 1);
  const double c = 0.5 * (n - 1);
  for (int iy = 0; iy < n; ++iy) {
    for (int ix = 0; ix < n; ++ix) {
      // 200 pc spaxels, h = 2 kpc = 10 spaxels; 4e7 Msun per central spaxel.
      base.flux(ix, iy) = 4.0e7 * std::exp(-std::hypot(ix - c, iy - c) / 10.0);
      base.velocity(ix, iy) = 200.0 * std::tanh((ix - c) / 5.0);
    }
  }
  mock::NoiseOptions noise;
  auto noisy = base;
  mock::apply_photometry(noisy, noise);
  std::vector<int> n_bins;
  for (const bool from_noise_map : {false, true}) {
    auto maps = noisy;
    mock::BinningOptions binning;
    binning.target_sn = 50.0;
    binning.sn_from_noise_map = from_noise_map;
    const mock::SignalNoise sn =
        from_noise_map ? mock::noise_map_signal_noise(maps) : mock::poisson_signal_noise(maps, noise);
    double flux_before = 0.0;
    for (std::size_t i = 0; i < maps.flux.size(); ++i) {
      if (sn.noise[i] > 0.0) flux_before += maps.flux.values()[i];
    }
    const auto r = mock::voronoi_bin_maps(maps, binning, noise);
    INFO("S/N from " << (from_noise_map ? "FLUX_ERR" : "Poisson counts") << ": " << r.n_bins() << " bins, "
                     << r.flagged_bins().size() << " flagged");
    check_properties(r, sn, n, n, binning.target_sn);
    REQUIRE(maps.n_bins == r.n_bins());
    // Every spaxel is binned, negative (sky-subtracted) ones included: the
    // mean sky (1526.9 electrons) is not an integer, so no flux is exactly 0.
    for (const int id : r.bin_id) REQUIRE(id >= 0);
    double flux_after = 0.0;
    for (std::size_t i = 0; i < maps.flux.size(); ++i) {
      if (r.bin_id[i] >= 0) flux_after += maps.flux.values()[i];
      REQUIRE(std::isfinite(maps.velocity.values()[i]));
    }
    // Rounding of ~6e3 additions of mixed-sign fluxes (sky-subtracted noise).
    REQUIRE_THAT(flux_after, Catch::Matchers::WithinRel(flux_before, 1e-10));
    n_bins.push_back(r.n_bins());
  }
  // FLUX_ERR includes the sky (~1.5e3 electrons per spaxel, comparable to
  // the source), so its S/N is lower than the paper's source-only Poisson
  // S/N and the same target needs larger bins.
  REQUIRE(n_bins[0] > n_bins[1]);
}

TEST_CASE("Bins stay connected around scattered masked spaxels", "[voronoi][property]") {
  // One spaxel in 17 masked on a lattice: Voronoi regions restricted to the
  // remaining pixel centres fall apart in places (a dozen pieces at 101 x 101
  // before the connectivity step); every bin must end up 4-connected.
  const int n = 101;
  const auto sn = exp_disk(n, 900.0, n / 8.0);
  std::vector<std::uint8_t> mask(static_cast<std::size_t>(n * n), 1);
  for (int iy = 0; iy < n; ++iy) {
    for (int ix = 0; ix < n; ++ix) {
      if ((ix * 7 + iy * 13) % 17 == 0) mask[static_cast<std::size_t>(iy * n + ix)] = 0;
    }
  }
  for (const auto method :
       {mock::VoronoiMethod::accretion, mock::VoronoiMethod::cvt, mock::VoronoiMethod::wvt}) {
    mock::VoronoiOptions opt;
    opt.target_sn = 40.0;
    opt.method = method;
    const auto r = mock::voronoi_bin(n, n, sn, mask, opt);
    check_properties(r, sn, n, n, opt.target_sn);
    for (std::size_t i = 0; i < mask.size(); ++i) REQUIRE((r.bin_id[i] >= 0) == (mask[i] != 0));
  }
}
