// Validation of the mock-observation options: one clear line per mistake,
// naming the key path, the value and what was expected. Conditions test
// finiteness first: an ordered comparison with NaN raises FE_INVALID.
#include "mock/observation_options.hpp"

#include <cmath>
#include <string>

#include "twcore/option_check.hpp"

namespace mock {
namespace {

using twcore::check_bounds;
using twcore::check_option;
using twcore::finite_non_negative;
using twcore::finite_positive;
using twcore::format_option_value;

// Largest number of velocity channels of a cube (memory: channels x spaxels).
constexpr int max_channels = 4096;

}  // namespace

void PsfOptions::validate(const std::string& path) const {
  check_bounds(fwhm_arcsec_bounds, path, "fwhm_arcsec", fwhm_arcsec, "arcsec (0 = no PSF)");
  check_bounds(beta_bounds, path, "beta", beta, "(Moffat index)");
  check_option(twcore::in_table(type), path, "type", static_cast<int>(type),
               "must be " + twcore::join_names(twcore::canonical_names<PsfType>()));
}

void NoiseOptions::validate(const std::string& path) const {
  check_option(finite_positive(mass_to_light), path, "mass_to_light", mass_to_light,
               "must be > 0 (Msun/Lsun)");
  check_option(std::isfinite(sky_mag_arcsec2), path, "sky_mag_arcsec2", sky_mag_arcsec2,
               "must be finite (mag/arcsec^2)");
  check_option(std::isfinite(zero_point_mag), path, "zero_point_mag", zero_point_mag, "must be finite (mag)");
  check_option(finite_positive(exposure_s), path, "exposure_s", exposure_s, "must be > 0 (s)");
  check_option(finite_positive(gain_e_per_adu), path, "gain_e_per_adu", gain_e_per_adu,
               "must be > 0 (e-/ADU)");
  check_option(finite_non_negative(velocity_noise_kms), path, "velocity_noise_kms", velocity_noise_kms,
               "must be >= 0 (km/s)");
}

void BinningOptions::validate(const std::string& path) const {
  check_option(finite_non_negative(target_sn), path, "target_sn", target_sn,
               "must be >= 0 (0 = no Voronoi binning)");
  check_option(twcore::in_table(average), path, "average", static_cast<int>(average),
               "must be " + twcore::join_names(twcore::canonical_names<BinAverage>()));
  check_option(twcore::in_table(counts), path, "counts", static_cast<int>(counts),
               "must be " + twcore::join_names(twcore::canonical_names<PoissonCounts>()));
}

int CubeOptions::n_channels() const {
  // Only meaningful after validate(); guarded so it never converts a NaN.
  if (!finite_positive(channel_kms) || !finite_positive(v_max_kms)) return 0;
  const double n = std::ceil(2.0 * v_max_kms / channel_kms - 1e-9);
  return n > max_channels ? max_channels + 1 : static_cast<int>(n);
}

void CubeOptions::validate(const std::string& path) const {
  check_option(finite_positive(channel_kms), path, "channel_kms", channel_kms, "must be > 0 (km/s)");
  check_option(finite_positive(v_max_kms), path, "v_max_kms", v_max_kms, "must be > 0 (km/s)");
  check_option(
      n_channels() <= max_channels, path, "v_max_kms", v_max_kms,
      "gives more than 4096 channels of " + format_option_value(channel_kms) + " km/s: widen channel_kms");
}

void ObservationOptions::validate(const std::string& path) const {
  check_option(finite_positive(distance_mpc), path, "distance_mpc", distance_mpc, "must be > 0 (Mpc)");
  check_option(finite_positive(fov_kpc), path, "fov_kpc", fov_kpc, "must be > 0 (kpc)");
  check_option(finite_positive(fine_pixel_pc), path, "fine_pixel_pc", fine_pixel_pc, "must be > 0 (pc)");
  check_option(finite_positive(spaxel_arcsec), path, "spaxel_arcsec", spaxel_arcsec, "must be > 0 (arcsec)");
  check_option(twcore::in_table(deposit), path, "deposit", static_cast<int>(deposit),
               "must be " + twcore::join_names(twcore::canonical_names<DepositScheme>()));
  psf.validate(path + ".psf");
  noise.validate(path + ".noise");
  binning.validate(path + ".binning");
  cube.validate(path + ".cube");
  // The grid sizes (FOV in spaxels, fine pixels per spaxel) are checked by
  // make_fine_grid(), which knows the resulting array sizes.
}

}  // namespace mock
