// Validation of the built-in galaxy's parameters: one clear line per
// mistake, naming the key path, the value and what was expected. Conditions
// test finiteness first: an ordered comparison with NaN raises FE_INVALID.
#include "mock/galaxy_model_params.hpp"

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

}  // namespace

void SpiralParams::validate(const std::string& path) const {
  // Checked even when disabled, so a typo does not lie in wait for the day
  // the spiral is switched on.
  check_option(std::isfinite(omega_kms_kpc), path, "omega_kms_kpc", omega_kms_kpc, "must be finite");
  check_bounds(mass_fraction_bounds, path, "mass_fraction", mass_fraction);
  check_bounds(amplitude_bounds, path, "amplitude", amplitude, "so that the surface density stays positive");
  check_bounds(pitch_deg_bounds, path, "pitch_deg", pitch_deg, "degrees");
  check_option(finite_positive(r0_kpc), path, "r0_kpc", r0_kpc, "must be > 0");
  check_option(finite_non_negative(r_inner_kpc), path, "r_inner_kpc", r_inner_kpc, "must be >= 0");
  check_option(std::isfinite(r_outer_kpc) && r_outer_kpc > r_inner_kpc, path, "r_outer_kpc", r_outer_kpc,
               ("must be > r_inner_kpc = " + format_option_value(r_inner_kpc)));
  check_option(std::isfinite(streaming), path, "streaming", streaming, "must be finite");
}

void OuterM2Params::validate(const std::string& path) const {
  check_bounds(amplitude_bounds, path, "amplitude", amplitude);
  check_option(finite_non_negative(r_inner_kpc), path, "r_inner_kpc", r_inner_kpc, "must be >= 0");
  check_option(std::isfinite(r_outer_kpc) && r_outer_kpc > r_inner_kpc, path, "r_outer_kpc", r_outer_kpc,
               ("must be > r_inner_kpc = " + format_option_value(r_inner_kpc)));
}

void ResponseParams::validate(const std::string& path) const {
  check_bounds(bar_strength_bounds, path, "bar_strength", bar_strength);
  check_option(finite_positive(bar_radius_kpc), path, "bar_radius_kpc", bar_radius_kpc, "must be > 0");
  check_bounds(time_gyr_bounds, path, "grow_gyr", grow_gyr, "Gyr");
  check_bounds(time_gyr_bounds, path, "settle_gyr", settle_gyr, "Gyr");
  check_bounds(steps_per_orbit_bounds, path, "steps_per_orbit", steps_per_orbit);
}

void GalaxyModelParams::validate(const std::string& path) const {
  check_option(twcore::in_table(kind), path, "kind", static_cast<int>(kind),
               "must be " + twcore::join_names(twcore::canonical_names<ModelKind>()));
  check_bounds(n_particles_bounds, path, "n_particles", n_particles);
  check_option(finite_positive(disk_mass_msun), path, "disk_mass_msun", disk_mass_msun, "must be > 0");
  check_option(finite_positive(scale_length_kpc), path, "scale_length_kpc", scale_length_kpc, "must be > 0");
  check_option(finite_non_negative(scale_height_kpc), path, "scale_height_kpc", scale_height_kpc,
               "must be >= 0 (0 = razor-thin)");
  check_option(finite_positive(r_max_kpc), path, "r_max_kpc", r_max_kpc, "must be > 0");
  check_option(finite_positive(bar_half_length_kpc), path, "bar_half_length_kpc", bar_half_length_kpc,
               "must be > 0");
  check_bounds(bar_amplitude_bounds, path, "bar_amplitude", bar_amplitude,
               "so that the surface density stays positive");
  check_option(std::isfinite(omega_bar_kms_kpc), path, "omega_bar_kms_kpc", omega_bar_kms_kpc,
               "must be finite");
  check_option(finite_positive(v_flat_kms), path, "v_flat_kms", v_flat_kms, "must be > 0");
  check_option(finite_positive(r_turn_kpc), path, "r_turn_kpc", r_turn_kpc,
               "must be > 0 (Omega_c = v_flat / sqrt(R^2 + r_turn^2) must stay finite at R = 0)");
  check_option(finite_non_negative(dispersion_kms), path, "dispersion_kms", dispersion_kms, "must be >= 0");
  check_option(std::isfinite(bar_streaming), path, "bar_streaming", bar_streaming, "must be finite");
  response.validate(path + ".response");
  // The response galaxy is one population of test particles in the bar
  // potential: the kinematic model's spiral and outer m = 2 do not apply.
  if (kind == ModelKind::response) {
    check_option(!spiral.enabled, path + ".spiral", "enabled", "true",
                 "must be false when model.kind = response");
    check_option(outer_m2.amplitude == 0.0, path + ".outer_m2", "amplitude", outer_m2.amplitude,
                 "must be 0 when model.kind = response");
  }
  spiral.validate(path + ".spiral");
  outer_m2.validate(path + ".outer_m2");
  // Where the bar and the outer m = 2 overlap their A(R) add up, and
  // 1 + A cos 2 theta > 0 needs A < 1 (a sufficient bound on the sum).
  if (outer_m2.r_inner_kpc < bar_half_length_kpc)
    check_option(bar_amplitude + outer_m2.amplitude < 1.0, path + ".outer_m2", "amplitude",
                 outer_m2.amplitude,
                 ("must be < 1 - bar_amplitude = " + format_option_value(1.0 - bar_amplitude) +
                  " where it overlaps the bar (r_inner_kpc < bar_half_length_kpc), so that the surface "
                  "density stays positive"));
  // Streaming carries mass radially; the m = 2 stream function must vanish
  // before the truncation edge, or continuity breaks there.
  if (bar_streaming != 0.0) {
    check_option(bar_half_length_kpc <= r_max_kpc, path, "bar_half_length_kpc", bar_half_length_kpc,
                 ("must be <= r_max_kpc = " + format_option_value(r_max_kpc) + " when bar_streaming != 0"));
    if (outer_m2.amplitude > 0.0)
      check_option(
          outer_m2.r_outer_kpc <= r_max_kpc, path + ".outer_m2", "r_outer_kpc", outer_m2.r_outer_kpc,
          ("must be <= model.r_max_kpc = " + format_option_value(r_max_kpc) + " when bar_streaming != 0"));
  }
  if (spiral.enabled) {
    check_option(n_particles >= 2, path, "n_particles", n_particles,
                 "must be >= 2 when model.spiral.enabled (at least one particle per population)");
  }
  if (spiral.enabled && spiral.streaming != 0.0) {
    check_option(spiral.r_outer_kpc <= r_max_kpc, path + ".spiral", "r_outer_kpc", spiral.r_outer_kpc,
                 ("must be <= model.r_max_kpc = " + format_option_value(r_max_kpc) + " when streaming != 0"));
  }
}

}  // namespace mock
