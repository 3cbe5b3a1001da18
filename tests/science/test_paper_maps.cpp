// Paper Sect. 4.4 (grid recasting) on rotated mocks of the built-in galaxy
// (Sect. 4.3, binning, is in test_paper_binning.cpp).
#include <catch2/catch.hpp>
#include <cmath>

#include "mock/recast.hpp"
#include "science_support.hpp"

using namespace science;

namespace {

// rms over PA_disk = 0..90 deg of the relative error of TW averaging.
double pa_scatter(double phi, const std::string& mode) {
  std::vector<double> e;
  for (double pa = 0.0; pa <= 90.0; pa += 10.0) {
    twcore::MapSet maps = view_maps(particles(), view(phi, 45.0, pa));
    twcore::TwOptions t = paper_tw(phi);
    if (mode == "recast") {
      maps = mock::recast_to_major_axis(maps);  // then whole-row (aligned) slits
    } else {
      t.footprint = mode == "exact" ? twcore::SlitFootprint::exact : twcore::SlitFootprint::irregular;
    }
    const auto w = omega(twcore::measure_tw_core(maps, t), "tw_average");
    REQUIRE(w);
    e.push_back((*w - omega_b) / omega_b);
  }
  double s = 0.0;
  for (const double x : e) s += x * x;
  return std::sqrt(s / static_cast<double>(e.size()));
}

}  // namespace

TEST_CASE("recasting: irregular slits scatter more over PA_disk than recast or exact footprints",
          "[.][science][recast]") {
  for (const double phi : {45.0, 135.0}) {
    const double irregular = pa_scatter(phi, "irregular");
    const double recast = pa_scatter(phi, "recast");
    const double exact = pa_scatter(phi, "exact");
    report(
        "recast phi %.0f i 45, PA_disk 0-90: rms relative error irregular %.4f, recast + aligned %.4f, exact "
        "%.4f",
        phi, irregular, recast, exact);
    // Paper Sect. 4.4: the whole-spaxel footprint of rotated slits is the
    // worst. Same particles in every case, so particle noise (~0.5% at
    // these views) is common to all three and the ordering is not noise.
    CHECK(irregular > recast);
    CHECK(irregular > exact);
  }
}
