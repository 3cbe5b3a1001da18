// The columns of twmock's tables (pipelines/output_columns.hpp). The
// descriptions are docs/OUTPUTS.md's "meaning" cells without the Markdown
// backquotes, the units its unit cells as astropy spells them; a column in
// the map's flux unit (F) or in Re carries none.
#include "pipelines/output_columns.hpp"

#include "pipelines/config_schema.hpp"

namespace pipelines {
namespace {

constexpr OutputColumn columns[] = {
    {"task", "task", "int64", "", "task id: 0, 1, ... in task order"},
    {"task", "snapshot", "string", "", "snapshot path, or model for the built-in galaxy"},
    {"task", "phi_bar", "float64", "deg",
     "the view: bar angle in the disk plane from the line of nodes (view.phi_bar)"},
    {"task", "incl", "float64", "deg", "the view: inclination (view.incl)"},
    {"task", "pa_disk", "float64", "deg",
     "the view: angle of the disk major axis from the grid's Y axis (view.pa_disk)"},
    {"task", "dpa", "float64", "deg",
     "the view: misalignment of the true disk from the assumed major axis (view.dpa)"},
    {"task", "seeing_fwhm", "float64", "arcsec", "PSF FWHM (0 when observation.psf.type is none)"},
    {"task", "slit_width", "float64", "arcsec", "pseudo-slit width"},
    {"task", "target_sn", "float64", "", "Voronoi target S/N (0 = no binning)"},
    {"results", "n_bins", "int64", "", "Voronoi bins (empty without binning)"},
    {"results", "recast", "string", "", "true if the grid was recast (Sect. 4.4)"},
    {"results", "footprint", "string", "", "aligned, irregular or exact"},
    {"results", "method", "string", "", "tw_average, tw_fit or mk"},
    {"results", "n_slits", "int64", "", "slits used by the method"},
    {"results", "n_pairs", "int64", "", "independent opposite slit pairs among them"},
    {"results", "omega_p", "float64", "km / (kpc s)", "measured pattern speed"},
    {"results", "omega_err", "float64", "km / (kpc s)",
     "its error bar (docs/TW_METHOD.md, \"Uncertainties\"); empty if none could be given (the reason says "
     "why)"},
    {"results", "omega_err_method", "string", "",
     "how omega_err was obtained: particle_jackknife (the default for simulations), particle_bootstrap, "
     "monte_carlo, scatter, pair_jackknife, slit_bootstrap; +propagated when the map noise was added in "
     "quadrature, propagated to first order through the slits' sums (tw.uncertainty.resampling: linear), "
     "+monte_carlo when it came from the Monte Carlo's draws (reobserve, the default), +profile_drift / "
     "+thin_disk / +slit_scatter / +fit_scatter when a failed consistency check widened it"},
    {"results", "omega_err_noise", "float64", "km / (kpc s)",
     "the noise error bar alone, before any consistency check widened it (equal to omega_err when none did)"},
    {"results", "omega_p_thin_disk", "float64", "km / (kpc s)",
     "Omega_p of the same view of a razor-thin copy of the particles, in-plane motions only (the thin-disk "
     "check, tw.uncertainty.thin_disk_check; docs/TW_METHOD.md, \"Consistency\"); empty when off or "
     "undefined"},
    {"results", "omega_true", "float64", "km / (kpc s)",
     "the model's Omega_b, snapshot.omega_true, or the intrinsic Omega_p (empty if unknown)"},
    {"results", "omega_true_source", "string", "",
     "where omega_true came from: model, config, intrinsic:single (the snapshot's velocities), "
     "intrinsic:series (snapshot.series), intrinsic (asked for but not measurable: reason says why), empty "
     "when unknown"},
    {"results", "rel_error", "float64", "", "(omega_p - omega_true) / omega_true"},
    {"results", "xc", "float64", "kpc", "adopted minor-axis centre offset Xc (Sect. 3.4)"},
    {"results", "vsys", "float64", "km / s", "adopted systemic velocity"},
    {"results", "xc_vsys_mode", "string", "",
     "how Xc and Vsys were obtained: light (default), paper_box or fixed (tw.xc_vsys.mode)"},
    {"results", "converge_dist_kpc", "float64", "kpc",
     "largest convergence half-length of the slits used (Sect. 4.1)"},
    {"results", "converge_dist_re", "float64", "",
     "converge_dist_kpc / Re, with Re = snapshot.re_kpc (a number, or intrinsic); empty without one"},
    {"results", "bar_half_length_kpc", "float64", "kpc",
     "the bar half-length the inner slits used (tw.bar_half_length_kpc, or the intrinsic one); 0 = "
     "data-driven inner slits"},
    {"results", "bar_half_length_source", "string", "",
     "where it came from: config (a number), model (the built-in model's, auto), intrinsic:<criterion> "
     "(measured on the snapshot: intrinsic, or auto for a snapshot), data-driven (no measured length)"},
    {"results", "status", "string", "", "ok, flagged or undefined"},
    {"results", "reason", "string", "",
     "why a value is flagged or undefined (\"; \"-separated: e.g. i = 0, an Xc/Vsys on a bound, a negative "
     "Omega_p, a truncated slit, too few slit pairs, a drift of the Omega_p profiles beyond the bar, with an "
     "instrument field \"... not converged inside the field\" (docs/INSTRUMENTS.md); the full list in "
     "docs/TW_METHOD.md, \"Statuses and reasons\")"},
    {"results", "notes", "string", "",
     "what a reader should know that neither flags the row nor widens its error bar (\"; \"-separated: a "
     "thin-disk shift within the error bar, Monte Carlo realisations on the exact footprint)"},
    {"results", "reason_codes", "string", "",
     "the ids of the row's reasons, \";\"-separated, each once, in the order of reason (the table below): "
     "filter rows on these, not on the text"},
    {"results", "note_codes", "string", "", "the ids of the row's notes, the same way"},
    {"slits", "slit", "int64", "",
     "index in the task: 0, 1, ... pair by pair from the major axis, side +1 first"},
    {"slits", "offset_arcsec", "float64", "arcsec",
     "offset of the slit's centre line from the major axis (signed)"},
    {"slits", "inner", "int64", "",
     "1 if the slit lies inside the projected bar (Sect. 4.2; or data-driven), else 0"},
    {"slits", "sum_sigma", "float64", "", "S = sum w F over the slit"},
    {"slits", "x_mean", "float64", "kpc", "<X> = B / S (Eq. 3), about the assumed centre"},
    {"slits", "v_mean", "float64", "km / s", "<V> = A / S (Eq. 2), V as given"},
    {"slits", "omega_p", "float64", "km / (kpc s)",
     "the slit's Omega_p with the adopted Xc, Vsys (Eq. 1); empty if undefined"},
    {"slits", "converge_dist_kpc", "float64", "kpc",
     "convergence half-length of the slit's Omega_p (Sect. 4.1)"},
    {"slits", "status", "string", "", "ok, flagged or undefined"},
    {"slits", "pair", "int64", "", "the opposite-slit pair: 1 = the pair nearest the major axis"},
    {"slits", "side", "int64", "", "+1 (Y > 0) or -1"},
    {"slits", "selected", "int64", "", "1 if chosen for the averages and fits (tw.slits), else 0"},
    {"slits", "half_length_kpc", "float64", "kpc",
     "usable half-length, the same on both sides of the minor axis"},
    {"slits", "length_limit", "string", "",
     "what set it: requested, field of view, coverage edge or masked spaxel (below)"},
    {"slits", "n_spaxels", "int64", "", "spaxels (grid cells) the slit covers"},
    {"slits", "sum_x_sigma", "float64", "", "B = sum w F X"},
    {"slits", "sum_v_sigma", "float64", "", "A = sum w F V"},
    {"slits", "x_mean_err", "float64", "kpc",
     "errors of <X>, <V> from FLUX_ERR / VEL_ERR; empty without error maps"},
    {"slits", "v_mean_err", "float64", "km / s",
     "errors of <X>, <V> from FLUX_ERR / VEL_ERR; empty without error maps"},
    {"slits", "mk_v_mean", "float64", "km / s",
     "<V> of the collapsed LOSVD spectrum (method mk, cube mode); else empty"},
    {"slits", "omega_sin_i", "float64", "km / (kpc s)", "Omega_p sin i (Eq. 1a)"},
    {"slits", "omega_err", "float64", "km / (kpc s)",
     "the slit's Omega_p error: the error maps' propagated noise and the particle resampling's spread, in "
     "quadrature when there are both"},
    {"slits", "omega_err_method", "string", "",
     "how omega_err was obtained: propagated (error maps), particle_jackknife / particle_bootstrap, "
     "particle_jackknife+propagated when both"},
    {"slits", "den_err", "float64", "", "noise of the TW denominator B - Xc S (same sources as omega_err)"},
    {"slits", "omega_p_bar_end", "float64", "km / (kpc s)",
     "Omega_p of the slit cut at 1.2 a_bar (the profile-drift check, docs/TW_METHOD.md)"},
    {"slits", "converge_dist_num_kpc", "float64", "kpc",
     "convergence half-lengths of A - Vsys S and of B - Xc S"},
    {"slits", "converge_dist_den_kpc", "float64", "kpc",
     "convergence half-lengths of A - Vsys S and of B - Xc S"},
    {"slits", "reason", "string", "", "why the slit is flagged or undefined"},
    {"profiles", "pair", "int64", "", "the slit, as in slits.csv"},
    {"profiles", "side", "int64", "", "the slit, as in slits.csv"},
    {"profiles", "offset_arcsec", "float64", "arcsec", "the slit, as in slits.csv"},
    {"profiles", "profile_half_length_kpc", "float64", "kpc", "half-length L the integrals run to"},
    {"profiles", "num", "float64", "", "integral of (V - Vsys) Sigma over |X| <= L (A - Vsys S)"},
    {"profiles", "den", "float64", "", "integral of (X - Xc) Sigma over |X| <= L (B - Xc S)"},
    {"profiles", "profile_omega_p", "float64", "km / (kpc s)", "num / den / sin i"},
    {"pa_scan", "trial_dpa", "float64", "deg",
     "trial dPA: the slits lie on a major axis turned by it from the assumed one"},
    {"pa_scan", "trial_pa_disk", "float64", "deg", "the equivalent PA_disk, pa_disk - trial_dpa"},
    {"pa_scan", "omega_p", "float64", "km / (kpc s)", "TW average at this trial"},
    {"pa_scan", "n_slits", "int64", "", "slits and opposite pairs with a defined Omega_p"},
    {"pa_scan", "n_pairs", "int64", "", "slits and opposite pairs with a defined Omega_p"},
    {"pa_scan", "s_pairs", "float64", "km2 / (kpc2 s2)",
     "the three scatters: opposite pairs, about the mean, their sum"},
    {"pa_scan", "s_mean", "float64", "km2 / (kpc2 s2)",
     "the three scatters: opposite pairs, about the mean, their sum"},
    {"pa_scan", "s_sum", "float64", "km2 / (kpc2 s2)",
     "the three scatters: opposite pairs, about the mean, their sum"},
    {"pa_scan", "goodness_pairs", "float64", "", "1 - (s - s_min) / (s_max - s_min) over the task's trials"},
    {"pa_scan", "goodness_mean", "float64", "", "1 - (s - s_min) / (s_max - s_min) over the task's trials"},
    {"pa_scan", "goodness_sum", "float64", "", "1 - (s - s_min) / (s_max - s_min) over the task's trials"},
    {"pa_scan", "best_dpa_pairs", "float64", "deg",
     "trial dPA each scatter prefers (the same on every row of the task)"},
    {"pa_scan", "best_dpa_mean", "float64", "deg",
     "trial dPA each scatter prefers (the same on every row of the task)"},
    {"pa_scan", "best_dpa_sum", "float64", "deg",
     "trial dPA each scatter prefers (the same on every row of the task)"},
    {"pa_scan", "status", "string", "", "the trial's status and why it is undefined"},
    {"pa_scan", "reason", "string", "", "the trial's status and why it is undefined"},
    {"radial_tw", "method", "string", "", "twr"},
    {"radial_tw", "r_in_kpc", "float64", "kpc",
     "the bin, in the disk plane (deprojected with the task's inclination about the adopted centre); the "
     "bins of tw.twr.bins_kpc, plus a flagged bin of its own for light inside the first or beyond the last "
     "edge"},
    {"radial_tw", "r_out_kpc", "float64", "kpc",
     "the bin, in the disk plane (deprojected with the task's inclination about the adopted centre); the "
     "bins of tw.twr.bins_kpc, plus a flagged bin of its own for light inside the first or beyond the last "
     "edge"},
    {"radial_tw", "omega_p", "float64", "km / (kpc s)", "the bin's pattern speed; empty when undefined"},
    {"radial_tw", "omega_err", "float64", "km / (kpc s)", "its error bar; empty if none"},
    {"radial_tw", "omega_err_method", "string", "",
     "particle_jackknife (simulations: the particle groups of the other methods, each replica solved with "
     "the same bins and regularisation strength) or particle_bootstrap, +monte_carlo when the map-noise "
     "Monte Carlo (the same realisations as the other methods) is added in quadrature; monte_carlo alone "
     "(maps with error maps); or least_squares (the covariance sigma^2 P P^T of the linear estimate, sigma^2 "
     "from the slits' residuals: the slits taken as independent, which they are not; flagged as untested)"},
    {"radial_tw", "status", "string", "",
     "ok, flagged or undefined, and why: beyond the light / the slits' reach, under-determined (the slits' "
     "light there does not separate the bin's speed from the others'), regularisation-dominated, outside the "
     "bins, negative Omega_p, no omega_err, fewer usable slits than bins"},
    {"radial_tw", "reason", "string", "",
     "ok, flagged or undefined, and why: beyond the light / the slits' reach, under-determined (the slits' "
     "light there does not separate the bin's speed from the others'), regularisation-dominated, outside the "
     "bins, negative Omega_p, no omega_err, fewer usable slits than bins"},
    {"radial_tw", "regularisation", "string", "", "tw.twr.regularisation"},
    {"radial_tw", "lambda", "float64", "", "the regularisation strength used (empty for none)"},
    {"radial_tw", "lambda_rule", "string", "",
     "none, gcv (generalised cross-validation), given (tw.twr.lambda)"},
    {"radial_tw", "resolution", "float64", "",
     "the bin's diagonal of the resolution matrix: the share of its value set by the data (1 = data alone)"},
    {"radial_tw", "n_slits", "int64", "", "usable slits with light in the bin"},
    {"radial_tw", "light", "float64", "", "summed flux of the slits' cells in the bin"},
    {"radial_tw", "omega_err_least_squares", "float64", "km / (kpc s)", "every error estimate computed"},
    {"radial_tw", "omega_err_particle_jackknife", "float64", "km / (kpc s)", "every error estimate computed"},
    {"radial_tw", "omega_err_particle_bootstrap", "float64", "km / (kpc s)", "every error estimate computed"},
    {"radial_tw", "omega_err_monte_carlo", "float64", "km / (kpc s)", "every error estimate computed"},
    {"radial_tw", "effective_dof", "float64", "",
     "trace of the hat matrix (the number of bins, unregularised and determined)"},
    {"radial_tw", "rms_residual_kms", "float64", "km / s",
     "rms of the slits' <V> - Vsys about the fitted model"},
    {"radial_tw", "rank", "int64", "", "numerical rank of the unregularised slit-by-bin system"},
    {"radial_tw", "n_equations", "int64", "", "usable slits (equations)"},
    {"results", "omega_sin_i", "float64", "km / (kpc s)", "Omega_p sin i, before the deprojection (Eq. 1a)"},
    {"results", "intercept_kms", "float64", "km / s",
     "the fitted line's intercept: <V> at <X> = 0 (TW fitting)"},
    {"results", "omega_err_scatter", "float64", "km / (kpc s)",
     "every error estimate computed: the slits' scatter, the pair jackknife, the slit bootstrap, the Monte "
     "Carlo over the map noise, the particle jackknife and bootstrap (docs/TW_METHOD.md, \"Uncertainties\"); "
     "empty where not computed"},
    {"results", "omega_err_jackknife", "float64", "km / (kpc s)",
     "every error estimate computed: the slits' scatter, the pair jackknife, the slit bootstrap, the Monte "
     "Carlo over the map noise, the particle jackknife and bootstrap (docs/TW_METHOD.md, \"Uncertainties\"); "
     "empty where not computed"},
    {"results", "omega_err_bootstrap", "float64", "km / (kpc s)",
     "every error estimate computed: the slits' scatter, the pair jackknife, the slit bootstrap, the Monte "
     "Carlo over the map noise, the particle jackknife and bootstrap (docs/TW_METHOD.md, \"Uncertainties\"); "
     "empty where not computed"},
    {"results", "omega_err_monte_carlo", "float64", "km / (kpc s)",
     "every error estimate computed: the slits' scatter, the pair jackknife, the slit bootstrap, the Monte "
     "Carlo over the map noise, the particle jackknife and bootstrap (docs/TW_METHOD.md, \"Uncertainties\"); "
     "empty where not computed"},
    {"results", "omega_err_particle_jackknife", "float64", "km / (kpc s)",
     "every error estimate computed: the slits' scatter, the pair jackknife, the slit bootstrap, the Monte "
     "Carlo over the map noise, the particle jackknife and bootstrap (docs/TW_METHOD.md, \"Uncertainties\"); "
     "empty where not computed"},
    {"results", "omega_err_particle_bootstrap", "float64", "km / (kpc s)",
     "every error estimate computed: the slits' scatter, the pair jackknife, the slit bootstrap, the Monte "
     "Carlo over the map noise, the particle jackknife and bootstrap (docs/TW_METHOD.md, \"Uncertainties\"); "
     "empty where not computed"},
    {"results", "layout", "string", "", "the map layout read: twmock, manga-dap, gist, phangs, user"},
    {"results", "pa_sky_deg", "float64", "deg", "sky PA of the receding half (N through E), if known"},
    {"results", "pa_disk_deg", "float64", "deg", "PA_disk on the grid"},
    {"results", "incl_deg", "float64", "deg", "inclination used"},
    {"results", "centre_x_pix", "float64", "pix", "centre used (0-based)"},
    {"results", "centre_y_pix", "float64", "pix", "centre used (0-based)"},
    {"results", "centre_ra_deg", "float64", "deg", "centre on the sky, if known"},
    {"results", "centre_dec_deg", "float64", "deg", "centre on the sky, if known"},
    {"results", "spaxel_arcsec", "float64", "arcsec", "spaxel size"},
    {"results", "distance_mpc", "float64", "Mpc", "distance"},
    {"results", "vsys_subtracted_kms", "float64", "km / s", "the systemic velocity the reader subtracted"},
    {"results", "vsys_file_kms", "float64", "km / s",
     "the systemic velocity in the file's frame: subtracted + the TW estimate's vsys"},
    {"results", "n_masked", "int64", "", "masked spaxels"},
};

const OutputColumn* find(const std::string& table, const std::string& name) {
  for (const OutputColumn& c : columns)
    if (table == c.table && name == c.name) return &c;
  return nullptr;
}

twcore::ColumnSpec spec(const OutputColumn& c) { return {c.name, c.datatype, c.unit, c.description}; }

// A swept key's unit in astropy's spelling (the schema spells km/s as km/s).
std::string astropy_unit(const std::string& unit) {
  if (unit == "km/s") return "km / s";
  if (unit == "km/s/kpc") return "km / (kpc s)";
  return unit;
}

}  // namespace

std::span<const OutputColumn> output_columns() { return columns; }

twcore::ColumnSpec column_spec(const std::string& table, const std::string& name) {
  if (const OutputColumn* c = find(table, name)) return spec(*c);
  if (const OutputColumn* c = find("task", name)) return spec(*c);
  if (const Field* f = find_field(name)) {  // a swept key's column, named by its key path
    // A number key's label is its config text; "number or null" may be "null".
    const bool number = f->type.rfind("number", 0) == 0 && f->type.find(" or ") == std::string::npos;
    const bool integer = f->type.rfind("integer", 0) == 0;
    return {name,
            number    ? "float64"
            : integer ? "int64"
                      : "string",
            astropy_unit(f->unit), "swept key: " + f->help};
  }
  return {name, "string", "", ""};
}

std::string ecsv_header(const std::string& table, const std::vector<std::string>& names) {
  std::vector<twcore::ColumnSpec> specs;
  specs.reserve(names.size());
  for (const auto& n : names) specs.push_back(column_spec(table, n));
  return twcore::ecsv_header(specs);
}

TableFile table_file(const std::string& stem, const std::vector<std::string>& columns,
                     twcore::TableFormat format) {
  return {twcore::table_file_name(stem, format),
          format == twcore::TableFormat::ecsv ? ecsv_header(stem, columns) : std::string()};
}

}  // namespace pipelines
