#pragma once
// The Tremaine-Weinberg method on a map set (paper Sect. 2.1, Eqs. 1-3):
// per slit, the integrals of Sigma, (X - Xc) Sigma and (V - Vsys) Sigma, <X>,
// <V>, Omega_p sin i and Omega_p; then TW averaging (mean over slits), TW
// fitting (slope of <V> against <X>: least squares and orthogonal distance),
// and Merrifield-Kuijken (<V> from the collapsed slit spectrum of a LOSVD
// cube). Also: Xc/Vsys (Sect. 3.4), the convergence test (Sect. 4.1), inner
// slits (Sect. 4.2), uncertainties, and a two-pattern-speed fit.
// docs/TW_METHOD.md gives the formulas, statuses and reasons.
//
// Cost: O(spaxels in the slits) per measurement plus O(n_lengths x spaxels)
// for the convergence profiles; no OpenMP threads unless Monte Carlo
// realisations are requested (and then only outside a parallel region).
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "twcore/maps.hpp"
#include "twcore/radial_tw.hpp"
#include "twcore/slits.hpp"
#include "twcore/tw_options.hpp"
#include "twcore/tw_status.hpp"
#include "twcore/xc_vsys.hpp"

namespace twcore {

// One point of a slit's convergence profile (paper Fig. 6), at half-length L.
struct ProfilePoint {
  double half_length_kpc = 0.0;
  double num = 0.0;               // integral of (V - Vsys) Sigma over |X| <= L (flux km/s)
  double den = 0.0;               // integral of (X - Xc) Sigma over |X| <= L (flux kpc)
  std::optional<double> omega_p;  // num / den / sin i (km/s/kpc)
};

struct SlitResult {
  SlitSpec spec;
  double offset_kpc = 0.0;
  double half_length_kpc = 0.0;  // usable, symmetric about the minor axis
  LengthLimit length_limit = LengthLimit::requested;
  int n_spaxels = 0;
  bool inner = false;          // inside the projected bar extent (or data-driven, see docs)
  bool profile_inner = false;  // data-driven: not past the |<X>| peak, and converged
  bool selected = false;       // chosen for the averages and fits (tw.slits)
  bool used = false;           // selected and defined
  // Raw sums about the assumed centre, V as given (SlitSums).
  double sum_sigma = 0.0;
  double sum_x_sigma = 0.0;
  double sum_v_sigma = 0.0;
  std::optional<double> x_mean_kpc;      // <X>, paper Eq. 3
  std::optional<double> v_mean_kms;      // <V>, paper Eq. 2
  std::optional<double> x_mean_err_kpc;  // from FLUX_ERR
  std::optional<double> v_mean_err_kms;  // from FLUX_ERR and VEL_ERR
  std::optional<double> mk_v_mean_kms;   // first moment of the collapsed LOSVD spectrum
  std::optional<double> omega_sin_i;     // paper Eq. 1a with the adopted Xc, Vsys
  std::optional<double> omega_p;
  // The map noise propagated from the error maps, and the particle noise of
  // the caller's first resampling, in quadrature when there are both.
  std::optional<double> omega_err;
  ErrorMethod omega_err_method = ErrorMethod::none;  // propagated, or the resampling's kind
  bool omega_err_adds_map_noise = false;             // a resampling's spread (+) the propagated noise

  std::optional<double> converge_dist_kpc;      // Omega_p (Sect. 4.1)
  std::optional<double> converge_dist_num_kpc;  // integral of (V - Vsys) Sigma
  std::optional<double> converge_dist_den_kpc;  // integral of (X - Xc) Sigma
  std::optional<double> den_err;                // noise of B - Xc S (error maps (+) particle resampling)
  std::optional<double> omega_p_bar_end;        // Omega_p of the slit cut at 1.2 a_bar (profile drift)
  // Noise of the slit's residual <V> - (a + b <X>) about the TW fit's line
  // (resampled, (+) the error maps'): the fits' consistency test, which,
  // like the slope, does not depend on Xc and Vsys.
  std::optional<double> fit_residual_err;
  std::vector<ProfilePoint> profile;
  TwStatus status = TwStatus::ok;
  Reasons reason;
  // Flagged for a reason that concerns the fits too (a truncated slit), not
  // only this slit's Omega_p at the adopted Xc, Vsys (which a fitted slope
  // does not use): the fits count only these (docs/TW_METHOD.md).
  bool fit_flagged = false;
};

// One TW variant's result (a row of results.csv). omega_err is the adopted
// error bar and omega_err_method says how it was obtained; every estimate
// that was computed is kept beside it (docs/TW_METHOD.md, "Uncertainties").
struct MethodResult {
  TwVariant variant = TwVariant::tw_average;
  std::string name;  // to_string(variant)
  std::optional<double> omega_p;
  std::optional<double> omega_err;
  std::optional<double> omega_err_noise;  // omega_err before any consistency widening (the noise alone)
  std::string omega_err_method;  // e.g. "particle_jackknife", "particle_jackknife+monte_carlo"; empty if none
  std::optional<double> omega_sin_i;
  std::optional<double> intercept_kms;  // fits: <V> at <X> = 0
  // tw_average: rms scatter across the slits (paper Sect. 4.6); fits: the
  // slope's standard error from the residuals (OLS) or York's (tw_fit_odr).
  std::optional<double> omega_err_scatter;
  std::optional<double> omega_err_jackknife;  // delete-one-pair jackknife (Xc, Vsys re-estimated)
  std::optional<double> omega_err_bootstrap;  // over slits
  std::optional<double> omega_err_monte_carlo;
  std::optional<double> omega_err_particle_jackknife;  // from the caller's Resampling
  std::optional<double> omega_err_particle_bootstrap;
  // Consistency checks (docs/TW_METHOD.md, "Consistency"): chi2 of the used
  // slits' Omega_p about their mean against their own errors (TW averaging,
  // MK) or of their <V> about the fitted line (the fits; needs per-slit
  // errors), and the profile drift: Omega_p minus the same variant on slits
  // cut at 1.2 a_bar (where a bar's profile has converged, paper Sect. 4.1),
  // with its noise from the resamplings.
  std::optional<double> chi2_slits;
  int chi2_dof = 0;
  // The shift of Omega_p that the slits' scatter beyond their errors can
  // carry: the excess rms over sqrt(independent pairs) (TW averaging, MK),
  // or the slope error that the residuals' excess gives (the fits). The
  // chi2 screen widens omega_err by it and flags only beyond
  // tw.uncertainty.flag_tolerance (docs/TW_METHOD.md, "Consistency").
  std::optional<double> scatter_shift;
  std::optional<double> omega_p_bar_end;
  std::optional<double> drift_err;
  std::optional<double> omega_p_thin_disk;  // the same view of a razor-thin copy of the source (Resampling)
  int n_slits = 0;
  int n_pairs = 0;  // independent opposite pairs among the used slits
  TwStatus status = TwStatus::undefined;
  Reasons reason;
  // What a reader should know that neither changes the status nor widens
  // omega_err: checks whose failures were found no more often wrong than ok
  // rows (docs/VALIDATION.md, "Flags").
  Reasons notes;
};

// Inner and outer slope of <V> against <X> with a break in |offset| (bar and
// spiral patterns): the break minimising the summed squared residuals, each
// side with >= 2 slits; preferred when its BIC beats a single line's.
struct TwoPatternFit {
  TwStatus status = TwStatus::undefined;
  Reasons reason;
  std::optional<double> omega_inner;
  std::optional<double> omega_outer;
  std::optional<double> break_offset_arcsec;
  bool preferred = false;
  double bic_one = 0.0;
  double bic_two = 0.0;
};

struct TwResult {
  std::vector<SlitResult> slits;
  std::vector<MethodResult> methods;
  XcVsysFit xc_vsys;
  TwoPatternFit two_pattern;
  SlitFootprint footprint = SlitFootprint::exact;
  double incl_deg = 0.0;
  double sin_i = 0.0;
  double pa_disk_deg = 90.0;
  std::optional<double> phi_bar_deg;  // used for the inner slits
  std::string phi_bar_source;         // "options", "provenance", "measured", "none"
  std::optional<double> inner_extent_kpc;
  std::string inner_rule;          // how inner slits were chosen
  bool error_maps = false;         // the maps carried FLUX_ERR or VEL_ERR
  // omega_err_monte_carlo is the map noise propagated to first order through
  // the slits' sums (linear resampling), not the spread of draws.
  bool map_noise_linear = false;
  std::optional<double> slit_rms;  // rms of the used slits' Omega_p about their mean
  std::optional<RadialTwResult> radial_tw;  // methods containing twr: Omega_p(R) (radial_tw.hpp)

  // The method with that name, or nullptr.
  const MethodResult* method(const std::string& name) const;
  const MethodResult* method(TwVariant variant) const;
  MethodResult* method(TwVariant variant);
};

// Re-observations of the maps' source that only the caller can make (twcore
// knows nothing of particles): e.g. the particles of a simulation left out by
// group (particle_jackknife) or re-drawn with replacement
// (particle_bootstrap), each projected again. `replicas` returns
// measure_tw_core(replica maps, core) for every replica. From them come the
// method's omega_err_particle_* (jackknife: sqrt((K - 1)/K sum (t_k -
// mean)^2); bootstrap: the sample standard deviation), each slit's omega_err
// and den_err where no error maps gave them, and the flag of a slit whose TW
// denominator is within its noise.
//
// With thin_disk, `replicas` returns one re-observation instead: the source
// as a razor-thin disk with in-plane motions only (mock::ViewParams::
// thin_disk). TW holds exactly for it whatever the disk's thickness and
// vertical motions, so the difference to it is the bias those bring in
// (MethodResult::omega_p_thin_disk; flagged beyond the noise error bar).
//
// Linear resampling: instead of `replicas`, `sums` returns every replica's
// sums over the nominal measurement's slits (the whole slits, and, when
// bar_end_kpc > 0, the slits cut at that half-length), e.g. from the
// replica's maps without measuring them. The nonlinear steps of the nominal
// measurement are then held in the replicas (slit layout and mask, inner
// and used slits, Xc; Vsys refitted at that Xc in closed form), and the map
// noise is propagated to first order through the same sums instead of the
// Monte Carlo's draws (unless PA, centre or inclination errors are drawn).
struct ReplicaSums {
  std::vector<SlitSums> full;
  std::vector<SlitSums> bar_end;  // empty when bar_end_kpc == 0
};
struct Resampling {
  ErrorMethod kind = ErrorMethod::particle_jackknife;
  std::function<std::vector<TwResult>(const TwOptions& core)> replicas;
  bool thin_disk = false;
  std::function<std::vector<ReplicaSums>(std::span<const Slit> slits, double bar_end_kpc)> sums = nullptr;
};

// Measures maps with options (validated, path "tw"), with the caller's
// resamplings of the source, if any, before the error bar is adopted. Throws
// InputError if maps are inconsistent or no inclination is given
// (geometry.incl_deg), and ConfigError for an impossible slit layout.
TwResult measure_tw(const MapSet& maps, const TwOptions& options,
                    std::span<const Resampling> resamplings = {});

// The same, without convergence profiles and uncertainties: what one Monte
// Carlo realisation or one PA trial costs.
TwResult measure_tw_core(const MapSet& maps, const TwOptions& options);

// The methods `twmock measure` and twmock.measure() run when none are
// given: TW averaging and fitting, and the MK method when the maps carry an
// LOSVD cube (without one it has nothing to measure).
std::vector<TwMethod> default_methods(const MapSet& maps);

}  // namespace twcore
