// survey_py_seed <out.fits> <n> <spaxel"> <distance Mpc> <incl> <PA_disk> <phi_bar>:
// the built-in continuity-exact galaxy (mock::GalaxyModel::analytic_maps,
// docs/MODEL.md; Omega_b = 36.3 km/s/kpc by construction) as a twmock mock
// of n x n spaxels, point-sampled (supersample 1) so that survey files cut
// from it by whole-pixel operations keep its TW integrals exactly. The
// astropy writers of survey_writers.py lay it out as MaNGA DAP, nGIST and
// PHANGS-MUSE products (tests/pipelines/survey_py.cmake).
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>

#include "mock/galaxy_model.hpp"
#include "twcore/fits_io.hpp"

int main(int argc, char* argv[]) {
  if (argc != 8) {
    std::fprintf(stderr,
                 "usage: survey_py_seed <out.fits> <n> <spaxel> <distance> <incl> <pa_disk> <phi_bar>\n");
    return 2;
  }
  try {
    const auto num = [&](int k) { return std::strtod(argv[k], nullptr); };
    const mock::GalaxyModel model(mock::GalaxyModelParams{});
    mock::ViewParams view;
    view.incl_deg = num(5);
    view.pa_disk_deg = num(6);
    view.phi_bar_deg = num(7);
    mock::AnalyticGrid grid;
    grid.nx = grid.ny = std::atoi(argv[2]);
    grid.spaxel_arcsec = num(3);
    grid.distance_mpc = num(4);
    grid.supersample = 1;
    const std::filesystem::path out(argv[1]);
    if (out.has_parent_path()) std::filesystem::create_directories(out.parent_path());
    twcore::write_maps(model.analytic_maps(view, grid), out);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "survey_py_seed: %s\n", e.what());
    return 1;
  }
  return 0;
}
