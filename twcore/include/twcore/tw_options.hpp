#pragma once
// Options of a TW measurement on a map set. Plain structs: pipelines maps the
// YAML `tw:` section onto them and `twmock measure` maps its flags.
#include <optional>
#include <string>
#include <vector>

#include "twcore/enum_names.hpp"
#include "twcore/option_check.hpp"
#include "twcore/radial_tw.hpp"

namespace twcore {

// twr: the radial TW, Omega_p(R) in bins (radial_tw.hpp); its rows are
// TwResult::radial_tw, not variants.
enum class TwMethod { tw_average, tw_fit, mk, twr };
inline constexpr EnumName<TwMethod> tw_method_names[] = {{"tw_average", TwMethod::tw_average},
                                                         {"tw_fit", TwMethod::tw_fit},
                                                         {"mk", TwMethod::mk},
                                                         {"twr", TwMethod::twr}};
constexpr std::span<const EnumName<TwMethod>> enum_names(TwMethod) { return tw_method_names; }
// The rows of a result: tw_fit also gives the orthogonal-distance fit.
enum class TwVariant { tw_average, tw_fit, tw_fit_odr, mk };
inline constexpr EnumName<TwVariant> tw_variant_names[] = {{"tw_average", TwVariant::tw_average},
                                                           {"tw_fit", TwVariant::tw_fit},
                                                           {"tw_fit_odr", TwVariant::tw_fit_odr},
                                                           {"mk", TwVariant::mk}};
constexpr std::span<const EnumName<TwVariant>> enum_names(TwVariant) { return tw_variant_names; }
// How an omega_err was obtained (results.csv omega_err_method;
// docs/TW_METHOD.md, "Uncertainties"). automatic: the default per input type.
enum class ErrorMethod {
  none,
  automatic,
  scatter,             // the paper's slit rms (tw_average) or the fit's formal slope error
  pair_jackknife,      // delete-one-pair jackknife
  slit_bootstrap,      // bootstrap over slits
  monte_carlo,         // map noise (FLUX_ERR, VEL_ERR) and PA / centre / inclination
  particle_jackknife,  // particles split in groups, each left out in turn and re-observed (pipelines)
  particle_bootstrap,  // particles re-drawn with replacement and re-observed (pipelines)
  propagated           // per slit: linear propagation of the error maps
};
// "auto" is written; "automatic" is accepted too (twmock measure --omega-err).
inline constexpr EnumName<ErrorMethod> error_method_names[] = {
    {"none", ErrorMethod::none},
    {"auto", ErrorMethod::automatic},
    {"automatic", ErrorMethod::automatic},
    {"scatter", ErrorMethod::scatter},
    {"pair_jackknife", ErrorMethod::pair_jackknife},
    {"slit_bootstrap", ErrorMethod::slit_bootstrap},
    {"monte_carlo", ErrorMethod::monte_carlo},
    {"particle_jackknife", ErrorMethod::particle_jackknife},
    {"particle_bootstrap", ErrorMethod::particle_bootstrap},
    {"propagated", ErrorMethod::propagated}};
constexpr std::span<const EnumName<ErrorMethod>> enum_names(ErrorMethod) { return error_method_names; }
// The estimates a user may ask for as omega_err (tw.uncertainty.omega_err):
// none and propagated are outcomes, not choices.
inline constexpr ErrorMethod omega_err_choices[] = {
    ErrorMethod::automatic,         ErrorMethod::scatter,     ErrorMethod::pair_jackknife,
    ErrorMethod::slit_bootstrap,    ErrorMethod::monte_carlo, ErrorMethod::particle_jackknife,
    ErrorMethod::particle_bootstrap};

// How the caller's particle jackknife makes its replicas (pipelines;
// docs/TW_METHOD.md, "Linear resampling"): linear, each replica's slit sums
// from its maps with the nominal measurement's nonlinear steps held and the
// map noise propagated to first order (Resampling::sums); reobserve, each
// replica re-observed and re-measured, the map noise by Monte Carlo draws.
enum class ParticleResampling { linear, reobserve };
inline constexpr EnumName<ParticleResampling> particle_resampling_names[] = {
    {"linear", ParticleResampling::linear}, {"reobserve", ParticleResampling::reobserve}};
constexpr std::span<const EnumName<ParticleResampling>> enum_names(ParticleResampling) {
  return particle_resampling_names;
}

enum class SlitFootprint { aligned, irregular, exact };
inline constexpr EnumName<SlitFootprint> slit_footprint_names[] = {{"aligned", SlitFootprint::aligned},
                                                                   {"irregular", SlitFootprint::irregular},
                                                                   {"exact", SlitFootprint::exact}};
constexpr std::span<const EnumName<SlitFootprint>> enum_names(SlitFootprint) { return slit_footprint_names; }
// list: explicit offsets (slit_offsets_arcsec), given as numbers, not by name.
enum class SlitSelection { inner, all, list };
inline constexpr EnumName<SlitSelection> slit_selection_names[] = {
    {"inner", SlitSelection::inner}, {"all", SlitSelection::all}, {"list", SlitSelection::list}};
constexpr std::span<const EnumName<SlitSelection>> enum_names(SlitSelection) { return slit_selection_names; }
// How Xc and Vsys are obtained (xc_vsys.hpp): Xc from the light and Vsys by
// least squares at it (default), the paper's box minimisation, or fixed.
enum class XcVsysMode { light, paper_box, fixed };
inline constexpr EnumName<XcVsysMode> xc_vsys_mode_names[] = {
    {"light", XcVsysMode::light}, {"paper_box", XcVsysMode::paper_box}, {"fixed", XcVsysMode::fixed}};
constexpr std::span<const EnumName<XcVsysMode>> enum_names(XcVsysMode) { return xc_vsys_mode_names; }

struct XcVsysOptions {
  XcVsysMode mode = XcVsysMode::light;
  // paper_box: the search box (paper 3.4). light: the plausible range; an
  // estimate outside it is kept and flagged (the assumed centre is off).
  double xc_min_pc = -400.0, xc_max_pc = 400.0;
  double vsys_min_kms = -10.0, vsys_max_kms = 10.0;
  double xc_pc = 0.0;  // mode fixed
  double vsys_kms = 0.0;
};

struct ConvergenceOptions {
  double tolerance = 0.10;  // relative band about the value at the longest slit
  int n_lengths = 50;       // half-lengths sampled from one spaxel to half_length_kpc
  static constexpr Bounds tolerance_bounds{0.0, 1.0, true, true};
  // A slit spans at most a few hundred spaxels, so more samples repeat the
  // same half-lengths; 1e5 once made 6 GB of profile rows per task.
  static constexpr Bounds n_lengths_bounds{2.0, 1.0e4};
};

struct UncertaintyOptions {
  ErrorMethod omega_err = ErrorMethod::automatic;  // which estimate becomes omega_err
  // Fewer independent opposite slit pairs than this: flagged (the slit
  // scatter is no error bar when the Vsys fit forces two slits to agree).
  int min_pairs = 3;
  int n_bootstrap = 0;  // resamples of the slits (0 = off)
  // Realisations of the map noise and of PA / centre / inclination errors;
  // run only if the maps have error maps or a sigma_* > 0 (0 = off).
  int n_monte_carlo = 20;
  // Re-observations of the source made by the caller (pipelines: particles
  // left out by group, or re-drawn with replacement); twcore only takes their
  // measurements (apply_resamples).
  int particle_groups = 16;          // jackknife groups (0 = off)
  int n_particle_bootstrap = 0;      // bootstrap draws (0 = off)
  // How the jackknife's replicas are made. reobserve by default: linear's
  // error bars differed by 20-30% from the re-observed ones on the oval
  // test galaxy, which let a +46% TW-fitting row pass as ok there
  // (docs/VALIDATION.md, "Linear resampling and the flags").
  ParticleResampling resampling = ParticleResampling::reobserve;
  bool thin_disk_check = true;       // also a razor-thin re-observation (Resampling::thin_disk)
  // A measured systematic shift of Omega_p (profile drift, thin-disk check)
  // beyond this fraction flags the row; a smaller significant one widens
  // omega_err and is a note. The 5% of "more than 5% off", with which
  // docs/VALIDATION.md measures each flag's precision.
  double flag_tolerance = 0.05;
  double sigma_pa_deg = 0.0;         // user's PA uncertainty
  double sigma_centre_arcsec = 0.0;  // user's centre uncertainty
  double sigma_incl_deg = 0.0;       // user's inclination uncertainty
  unsigned long long seed = 2024;
  static constexpr Bounds min_pairs_bounds{1.0, 1.0e4};
  static constexpr Bounds flag_tolerance_bounds{0.0, 1.0};
  // 1e6 resamples of the slits or of the map noise: far beyond any useful
  // error bar, and a bound on the run time; a particle re-draw re-observes
  // the whole source, so 1e5 of them already take days.
  static constexpr Bounds n_bootstrap_bounds{0.0, 1.0e6};
  static constexpr Bounds n_monte_carlo_bounds{0.0, 1.0e6};
  static constexpr Bounds n_particle_bootstrap_bounds{0.0, 1.0e5};
  // 0 = off; one group cannot be left out.
  static constexpr Bounds particle_groups_bounds{0.0, 255.0, false, false, false, true};
};

struct TwOptions {
  std::vector<TwMethod> methods = {TwMethod::tw_average, TwMethod::tw_fit};
  double slit_width_arcsec = 1.2;
  double half_length_kpc = 10.0;
  SlitSelection slits = SlitSelection::inner;
  std::vector<double> slit_offsets_arcsec;  // used when slits == list
  int n_slit_pairs = 0;                     // 0 = as many as fit inside the field of view
  double bar_half_length_kpc = 4.6;         // for selecting inner slits; 0 = data-driven only
  double bar_ellipticity = 0.47;            // 1 - b/a of the bar (paper Sect. 4.2); 1 = a thin line
  std::optional<double> phi_bar_deg;        // bar angle, when known, for the projected bar extent
  SlitFootprint footprint = SlitFootprint::aligned;
  XcVsysOptions xc_vsys;
  ConvergenceOptions convergence;
  UncertaintyOptions uncertainty;
  RadialTwOptions twr;  // methods containing twr
  // An offset is non-zero (a slit on the major axis has no TW signal), and
  // |offset| <= 1e6 arcsec (278 deg) bounds every pixel index made from it
  // (1e308 once overflowed a double -> int conversion in the slit layout).
  static constexpr Bounds slit_offset_bounds{-1.0e6, 1.0e6, false, false, true};
  static constexpr Bounds n_slit_pairs_bounds{0.0, 1.0e4};
  static constexpr Bounds bar_ellipticity_bounds{0.0, 1.0};
  void validate(const std::string& path) const;  // path: "tw"
};

}  // namespace twcore
