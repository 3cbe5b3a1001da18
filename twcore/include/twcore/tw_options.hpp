#pragma once
// Options of a TW measurement on a map set. Plain structs: pipelines maps the
// YAML `tw:` section onto them and `twmock measure` maps its flags.
#include <optional>
#include <string>
#include <vector>

namespace twcore {

enum class TwMethod { tw_average, tw_fit, mk };
enum class SlitFootprint { aligned, irregular, exact };
enum class SlitSelection { inner, all, list };

struct XcVsysOptions {
  bool fit = true;  // minimise the opposite-pair scatter (paper 3.4)
  double xc_min_pc = -400.0, xc_max_pc = 400.0;
  double vsys_min_kms = -10.0, vsys_max_kms = 10.0;
  bool xc_from_light = true;  // resolve the Xc-Vsys degeneracy with the light centroid (xc_vsys.hpp)
  double xc_pc = 0.0;         // fixed values used when fit == false
  double vsys_kms = 0.0;
};

struct ConvergenceOptions {
  double tolerance = 0.10;  // relative band about the value at the longest slit
  int n_lengths = 50;       // half-lengths sampled from one spaxel to half_length_kpc
};

struct UncertaintyOptions {
  int n_bootstrap = 0;               // resamples of the slits (0 = off)
  int n_monte_carlo = 0;             // noise / geometry realisations (0 = off)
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
  double bar_ellipticity = 1.0;             // 1 - b/a of the bar for the inner-slit extent; 1 = a line
  std::optional<double> phi_bar_deg;        // bar angle, when known, for the projected bar extent
  SlitFootprint footprint = SlitFootprint::aligned;
  XcVsysOptions xc_vsys;
  ConvergenceOptions convergence;
  UncertaintyOptions uncertainty;
  void validate(const std::string& path) const;  // path: "tw"
};

}  // namespace twcore
