#pragma once
// Options of a TW measurement on a map set. Plain structs: pipelines maps the
// YAML `tw:` section onto them and `twmock measure` maps its flags.
#include <optional>
#include <string>
#include <vector>

namespace twcore {

enum class TwMethod { tw_average, tw_fit, mk };
// The rows of a result: tw_fit also gives the orthogonal-distance fit.
enum class TwVariant { tw_average, tw_fit, tw_fit_odr, mk };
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
enum class SlitFootprint { aligned, irregular, exact };
enum class SlitSelection { inner, all, list };
// How Xc and Vsys are obtained (xc_vsys.hpp): Xc from the light and Vsys by
// least squares at it (default), the paper's box minimisation, or fixed.
enum class XcVsysMode { light, paper_box, fixed };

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
  double sigma_pa_deg = 0.0;         // user's PA uncertainty
  double sigma_centre_arcsec = 0.0;  // user's centre uncertainty
  double sigma_incl_deg = 0.0;       // user's inclination uncertainty
  unsigned long long seed = 2024;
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
  void validate(const std::string& path) const;  // path: "tw"
};

}  // namespace twcore
