// One mock IFS view: deposit -> PSF -> rebin (-> cube) (observe.hpp).
#include "mock/observe.hpp"

#include <string>

#include "mock/cube.hpp"
#include "mock/psf.hpp"
#include "mock/rebin.hpp"
#include "twcore/error.hpp"

namespace mock {

SpaxelSums convolve_and_rebin(const FineMaps& fine, const PsfOptions& psf, PsfConvolver& convolver) {
  const FineGrid& g = fine.grid;
  const int o = g.fov_origin_fine();
  SpaxelSums s;
  if (psf_is_identity(psf)) {
    s.sigma = rebin_block(fine.sigma, g.ratio, o, o, g.n_spaxels, g.n_spaxels);
    s.vsigma = rebin_block(fine.vsigma, g.ratio, o, o, g.n_spaxels, g.n_spaxels);
    if (fine.v2sigma) s.v2sigma = rebin_block(*fine.v2sigma, g.ratio, o, o, g.n_spaxels, g.n_spaxels);
    return s;
  }
  const auto kernel = convolver.kernel(psf, g.fine_pixel_arcsec());
  if (kernel->half_width > o) {
    throw twcore::ConfigError("observation.psf.fwhm_arcsec = " + std::to_string(psf.fwhm_arcsec) +
                              ": the PSF reaches " + std::to_string(kernel->half_width) +
                              " fine pixels but the fine grid's margin is " + std::to_string(o) +
                              ": make the grid with this PSF (make_fine_grid)");
  }
  const BlockWindow w{g.ratio, o, o, g.n_spaxels, g.n_spaxels};
  std::vector<const twcore::Image*> maps = {&fine.sigma, &fine.vsigma};
  if (fine.v2sigma) maps.push_back(&*fine.v2sigma);
  auto out = convolver.convolve_rebin(*kernel, maps, w);
  s.sigma = std::move(out[0]);
  s.vsigma = std::move(out[1]);
  if (fine.v2sigma) s.v2sigma = std::move(out[2]);
  return s;
}

twcore::MapSet assemble_maps(const SpaxelSums& sums, const FineGrid& grid, const ViewParams& view,
                             const PsfOptions& psf, long long n_particles) {
  twcore::MapSet m;
  Moments mom = moments_from_sums(sums.sigma, sums.vsigma, sums.v2sigma ? &*sums.v2sigma : nullptr);
  m.flux = sums.sigma;
  m.velocity = std::move(mom.velocity);
  m.dispersion = std::move(mom.dispersion);
  m.mask = std::move(mom.mask);
  m.flux_unit = "Msun/spaxel";
  m.geometry.spaxel_arcsec = grid.spaxel_arcsec;
  m.geometry.distance_mpc = grid.distance_mpc;
  m.geometry.centre_x_pix = grid.centre_spaxel();
  m.geometry.centre_y_pix = grid.centre_spaxel();
  m.geometry.pa_disk_deg = view.pa_disk_deg;  // the assumed PA: dPA is the unknown error
  m.geometry.incl_deg = observed_incl_deg(view.incl_deg);  // i > 90: seen from below (view.hpp)
  m.provenance.phi_bar_deg = view.phi_bar_deg;
  m.provenance.incl_deg = view.incl_deg;
  m.provenance.pa_disk_deg = view.pa_disk_deg;
  m.provenance.dpa_deg = view.dpa_deg;
  m.provenance.seeing_fwhm_arcsec = psf_is_identity(psf) ? 0.0 : psf.fwhm_arcsec;
  m.provenance.n_particles = n_particles;
  return m;
}

twcore::MapSet observe(const ParticleSet& particles, const ViewParams& view,
                       const ObservationOptions& options, PsfConvolver& convolver, Projector& projector) {
  const FineGrid grid = make_fine_grid(options);  // validates options
  FineMaps fine;
  projector.project(particles, view, grid, options.deposit, options.dispersion, fine);
  const SpaxelSums sums = convolve_and_rebin(fine, options.psf, convolver);
  twcore::MapSet m = assemble_maps(sums, grid, view, options.psf, static_cast<long long>(particles.size()));
  if (options.cube.enabled) {
    m.losvd = observe_cube(particles, view, grid, options.deposit, options.cube, options.psf, convolver);
  }
  return m;
}

twcore::MapSet observe(const ParticleSet& particles, const ViewParams& view,
                       const ObservationOptions& options, PsfConvolver& convolver) {
  Projector projector;
  return observe(particles, view, options, convolver, projector);
}

}  // namespace mock
