#pragma once
// Parameters of the built-in barred galaxy (the `model:` section of a config
// and `twmock make-galaxy`). Defaults follow the simulation of Zou et al.
// (Sect. 3.1). Member names are the YAML keys.
#include <string>

#include "twcore/enum_names.hpp"
#include "twcore/option_check.hpp"

namespace mock {

using twcore::to_string;

// Optional second population: a two-armed logarithmic spiral outside the bar
// with its own pattern speed.
struct SpiralParams {
  bool enabled = false;
  double omega_kms_kpc = 20.7;  // spiral pattern speed
  double mass_fraction = 0.2;   // fraction of the disk mass in the spiral population
  double amplitude = 0.5;       // B, peak relative density contrast of the arms (< 1)
  double pitch_deg = 20.0;      // pitch angle p; > 0 trailing (for rotation along +z), < 0 leading
  double r0_kpc = 6.0;          // reference radius of the arm phase ln(R/R0)/tan p
  double r_inner_kpc = 5.0;     // the arms start outside the bar
  double r_outer_kpc = 12.0;    // and fade beyond here
  double streaming = 0.0;       // radial streaming along the arms, as bar_streaming
  static constexpr twcore::Bounds mass_fraction_bounds{0.0, 1.0, true, true};
  // < 1 so that the surface density stays positive.
  static constexpr twcore::Bounds amplitude_bounds{0.0, 1.0, false, true};
  static constexpr twcore::Bounds pitch_deg_bounds{-90.0, 90.0, true, true, true};
  void validate(const std::string& path) const;  // path: "model.spiral"
  bool operator==(const SpiralParams&) const = default;
};

// Optional co-rotating m = 2 response beyond the bar (Zou et al., Sect. 4.1:
// in their N-body disk a feature turning at the bar's pattern speed extends
// to ~8 kpc, so the TW integrals converge there). It adds
// amplitude sin^2(pi (R - r_inner) / (r_outer - r_inner)) to the bar
// population's A(R) on (r_inner, r_outer), aligned with the bar, so the bar
// population's pattern, and continuity at Omega_b, are unchanged in kind.
struct OuterM2Params {
  double amplitude = 0.0;    // peak of the added A(R); 0 = off
  double r_inner_kpc = 4.0;  // from inside the bar end (4.6 kpc), so A(R) has no gap there,
  double r_outer_kpc = 8.0;  // to the paper's ~8 kpc
  static constexpr twcore::Bounds amplitude_bounds{0.0, 1.0, false, true};
  void validate(const std::string& path) const;  // path: "model.outer_m2"
  bool operator==(const OuterM2Params&) const = default;
};

// Which built-in galaxy: the kinematic model (its mean field constructed to
// satisfy continuity at Omega_b, mock/galaxy_model.hpp) or the response
// galaxy (test particles on orbits in a rotating bar potential,
// mock/response_model.hpp; docs/MODEL.md).
enum class ModelKind { kinematic, response };
inline constexpr twcore::EnumName<ModelKind> model_kind_names[] = {{"kinematic", ModelKind::kinematic},
                                                                   {"response", ModelKind::response}};
constexpr std::span<const twcore::EnumName<ModelKind>> enum_names(ModelKind) { return model_kind_names; }

// The response galaxy's bar potential and integration (model.response.*).
// The axisymmetric potential is the cored logarithmic one whose circular
// speed is the kinematic model's rotation curve (v_flat_kms, r_turn_kpc).
struct ResponseParams {
  // Bar potential Phi_b = -bar_strength v_flat^2 (x^2 - y^2) r_b^2 / (r_b^2 + r^2)^2
  // in the bar frame (x along the bar), r_b = bar_radius_kpc.
  double bar_strength = 0.25;
  double bar_radius_kpc = 3.0;
  double grow_gyr = 1.0;     // the bar grows smoothly from 0 over this time (Dehnen 2000)
  // Then the particles phase-mix in the steady bar. After 1 Gyr their m = 2
  // still librates by ~1 deg about the potential's, the same way in every
  // seed, so a short series is biased (docs/INTRINSIC.md); after 3 it has
  // mixed away.
  double settle_gyr = 3.0;
  int steps_per_orbit = 64;  // leapfrog steps per circular period at the particle's radius
  // Beyond ~1 the bar potential's well is deeper than the disk's: no longer
  // a perturbation, and orbits leave the disk.
  static constexpr twcore::Bounds bar_strength_bounds{0.0, 1.0};
  static constexpr twcore::Bounds time_gyr_bounds{0.0, 100.0};  // grow_gyr, settle_gyr
  // 16 steps per orbit keep leapfrog stable on the innermost orbits; 1e4 is
  // far beyond any need (a bound on the run time).
  static constexpr twcore::Bounds steps_per_orbit_bounds{16.0, 1.0e4};
  void validate(const std::string& path) const;  // path: "model.response"
  bool operator==(const ResponseParams&) const = default;
};

struct GalaxyModelParams {
  ModelKind kind = ModelKind::kinematic;
  long long n_particles = 1000000;
  unsigned long long seed = 1;
  double disk_mass_msun = 4.25e10;
  double scale_length_kpc = 1.9;
  double scale_height_kpc = 0.2;  // sech^2 scale height z0
  double r_max_kpc = 20.0;        // disk truncation radius
  double bar_half_length_kpc = 4.6;
  double bar_amplitude = 0.6;       // peak A(R) of Sigma0 (1 + A cos 2 theta), 0 <= A < 1
  double omega_bar_kms_kpc = 36.3;  // bar pattern speed Omega_b
  // Dimensionless radial streaming eps along the bar: u_R = -eps A R (Omega_c - Omega_b)
  // sin 2theta / (1 + A cos 2theta) in the bar frame, with u_theta adjusted so that
  // continuity still holds exactly (docs/MODEL.md). 0 = circular streamlines (v_R = 0);
  // eps ~ 2 h / R makes the streamlines follow the isodensity contours.
  double bar_streaming = 0.0;
  // Rising-then-flat rotation curve v_c(R) = v_flat R / sqrt(R^2 + r_turn^2). With
  // v_flat = 220 and r_turn = 2.5, Omega_c(R) = Omega_b at R_CR = 5.52 kpc = 1.20 a_bar
  // (a fast bar, as in the paper's simulation; docs/MODEL.md).
  double v_flat_kms = 220.0;
  double r_turn_kpc = 2.5;
  double dispersion_kms = 20.0;  // isotropic random velocity dispersion on top of the mean field
  SpiralParams spiral;
  OuterM2Params outer_m2;
  ResponseParams response;
  // 1e10 particles are 280 GB of positions and velocities: a typo, not a model.
  static constexpr twcore::Bounds n_particles_bounds{1.0, 1.0e10};
  // < 1 so that the surface density stays positive.
  static constexpr twcore::Bounds bar_amplitude_bounds{0.0, 1.0, false, true};
  void validate(const std::string& path) const;  // path: "model"
  bool operator==(const GalaxyModelParams&) const = default;
};

}  // namespace mock
