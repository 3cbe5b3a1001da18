#pragma once
// Analytic map sets for the TW tests on mock's model: the built-in galaxy
// model's razor-thin maps (mock::GalaxyModel::analytic_maps), on which the TW
// identity holds by construction (continuity is exact, the m = 2 part
// vanishes beyond the bar). twcore's own tests use tests/twcore/analytic_bar_maps.hpp.
#include "mock/galaxy_model.hpp"
#include "twcore/maps.hpp"

namespace tw_test {

inline mock::GalaxyModelParams bar_params() {
  mock::GalaxyModelParams p;  // the paper's galaxy: Omega_b = 36.3 km/s/kpc
  return p;
}

inline mock::GalaxyModelParams two_pattern_params() {
  mock::GalaxyModelParams p;
  p.spiral.enabled = true;  // spiral at 20.7 km/s/kpc between 5 and 12 kpc
  return p;
}

inline twcore::MapSet model_maps(const mock::GalaxyModel& model, double phi_bar_deg, double incl_deg,
                                 double pa_disk_deg = 90.0, double dpa_deg = 0.0, int population = -1,
                                 int n = 101, int supersample = 4) {
  mock::ViewParams view;
  view.phi_bar_deg = phi_bar_deg;
  view.incl_deg = incl_deg;
  view.pa_disk_deg = pa_disk_deg;
  view.dpa_deg = dpa_deg;
  mock::AnalyticGrid grid;
  grid.nx = grid.ny = n;
  grid.supersample = supersample;
  return model.analytic_maps(view, grid, population);
}

}  // namespace tw_test
