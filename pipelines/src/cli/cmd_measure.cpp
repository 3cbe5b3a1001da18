// twmock measure MAPS.fits: the TW method on an existing map set (a twmock mock
// or a real MaNGA / CALIFA / MUSE data product), a table on stdout and
// DIR/results.csv + DIR/slits.csv (docs/TW_METHOD.md, "twmock measure").
#include <fmt/core.h>

#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "cli/result_table.hpp"
#include "twcore/csv_table.hpp"
#include "twcore/error.hpp"
#include "twcore/fits_io.hpp"
#include "twcore/pa_diagnostic.hpp"
#include "twcore/tw_method.hpp"
#include "twcore/tw_tables.hpp"

namespace pipelines::cli {

namespace {

struct MeasureArgs {
  std::string maps;
  std::string out = ".";
  std::optional<double> incl_deg, pa_deg, spaxel_arcsec, distance_mpc;
  double slit_width_arcsec = 1.2;
  double half_length_kpc = 10.0;
  std::string footprint = "auto";
  std::vector<std::string> methods = {"tw_average", "tw_fit", "mk"};
  std::string slits = "inner";
  std::vector<double> offsets_arcsec;
  int n_pairs = 0;
  double bar_half_length_kpc = 4.6;
  std::optional<double> phi_bar_deg;
  bool no_xc_vsys_fit = false;
  std::string xc_vsys = "light";
  std::string omega_err = "auto";
  int min_pairs = 3;
  double bar_ellipticity = 0.47;
  int n_bootstrap = 0;
  int n_monte_carlo = 20;
  double sigma_pa_deg = 0.0, sigma_centre_arcsec = 0.0, sigma_incl_deg = 0.0;
  unsigned long long seed = 2024;
  bool pa_scan = false;
  twcore::FitsReadOptions fits;
};

std::string cell(const std::optional<double>& v, const char* format = "{:.4f}") {
  return v ? fmt::format(fmt::runtime(format), *v) : std::string("-");
}

twcore::TwOptions tw_options(const MeasureArgs& a, const twcore::MapSet& maps) {
  twcore::TwOptions o;
  o.methods.clear();
  for (const auto& m : a.methods) {
    if (m == "tw_average")
      o.methods.push_back(twcore::TwMethod::tw_average);
    else if (m == "tw_fit")
      o.methods.push_back(twcore::TwMethod::tw_fit);
    else if (m == "mk")
      o.methods.push_back(twcore::TwMethod::mk);
    else
      throw twcore::ConfigError("--methods " + m + ": expected tw_average, tw_fit or mk");
  }
  o.slit_width_arcsec = a.slit_width_arcsec;
  o.half_length_kpc = a.half_length_kpc;
  if (!a.offsets_arcsec.empty()) {
    o.slits = twcore::SlitSelection::list;
    o.slit_offsets_arcsec = a.offsets_arcsec;
  } else if (a.slits == "all") {
    o.slits = twcore::SlitSelection::all;
  } else if (a.slits != "inner") {
    throw twcore::ConfigError("--slits " + a.slits + ": expected inner or all");
  }
  o.n_slit_pairs = a.n_pairs;
  o.bar_half_length_kpc = a.bar_half_length_kpc;
  o.phi_bar_deg = a.phi_bar_deg;
  if (a.footprint == "auto") {
    // Whole rows where the major axis is on X_grid, exact fractions otherwise.
    o.footprint =
        maps.geometry.pa_disk_deg == 90.0 ? twcore::SlitFootprint::aligned : twcore::SlitFootprint::exact;
  } else if (a.footprint == "aligned") {
    o.footprint = twcore::SlitFootprint::aligned;
  } else if (a.footprint == "irregular") {
    o.footprint = twcore::SlitFootprint::irregular;
  } else if (a.footprint == "exact") {
    o.footprint = twcore::SlitFootprint::exact;
  } else {
    throw twcore::ConfigError("--footprint " + a.footprint + ": expected auto, aligned, irregular or exact");
  }
  o.bar_ellipticity = a.bar_ellipticity;
  if (a.xc_vsys == "light")
    o.xc_vsys.mode = twcore::XcVsysMode::light;
  else if (a.xc_vsys == "paper_box")
    o.xc_vsys.mode = twcore::XcVsysMode::paper_box;
  else if (a.xc_vsys == "fixed")
    o.xc_vsys.mode = twcore::XcVsysMode::fixed;
  else
    throw twcore::ConfigError("--xc-vsys " + a.xc_vsys + ": expected light, paper_box or fixed");
  if (a.no_xc_vsys_fit) o.xc_vsys.mode = twcore::XcVsysMode::fixed;
  const std::vector<std::pair<std::string, twcore::ErrorMethod>> errs = {
      {"auto", twcore::ErrorMethod::automatic},
      {"scatter", twcore::ErrorMethod::scatter},
      {"pair_jackknife", twcore::ErrorMethod::pair_jackknife},
      {"slit_bootstrap", twcore::ErrorMethod::slit_bootstrap},
      {"monte_carlo", twcore::ErrorMethod::monte_carlo}};
  bool known = false;
  for (const auto& [name, e] : errs)
    if (a.omega_err == name) {
      o.uncertainty.omega_err = e;
      known = true;
    }
  if (!known)
    throw twcore::ConfigError("--omega-err " + a.omega_err +
                              ": expected auto, scatter, pair_jackknife, slit_bootstrap or monte_carlo");
  o.uncertainty.min_pairs = a.min_pairs;
  o.uncertainty.n_bootstrap = a.n_bootstrap;
  o.uncertainty.n_monte_carlo = a.n_monte_carlo;
  o.uncertainty.sigma_pa_deg = a.sigma_pa_deg;
  o.uncertainty.sigma_centre_arcsec = a.sigma_centre_arcsec;
  o.uncertainty.sigma_incl_deg = a.sigma_incl_deg;
  o.uncertainty.seed = a.seed;
  o.validate("twmock measure");
  return o;
}

void print_result(const std::string& name, const twcore::TwResult& r) {
  std::printf("%s: i = %g deg, PA_disk = %g deg, footprint %s, %zu slits\n", name.c_str(), r.incl_deg,
              r.pa_disk_deg, twcore::to_string(r.footprint), r.slits.size());
  std::printf("inner slits: %s\n", r.inner_rule.c_str());
  std::printf("Xc = %.4f kpc, Vsys = %.3f km/s (%s%s%s)\n", r.xc_vsys.xc_kpc, r.xc_vsys.vsys_kms,
              twcore::to_string(r.xc_vsys.status), r.xc_vsys.reason.empty() ? "" : ": ",
              r.xc_vsys.reason.c_str());
  std::printf("%4s %9s %5s %9s %9s %10s %8s  %s\n", "slit", "off[\"]", "inner", "<X>[kpc]", "<V>[km/s]",
              "Omega_p", "conv", "status");
  int k = 0;
  for (const auto& s : r.slits) {
    std::printf("%4d %9.3f %5s %9s %9s %10s %8s  %s%s%s\n", k++, s.spec.offset_arcsec, s.inner ? "yes" : "no",
                cell(s.x_mean_kpc).c_str(), cell(s.v_mean_kms, "{:.3f}").c_str(), cell(s.omega_p).c_str(),
                cell(s.converge_dist_kpc, "{:.2f}").c_str(), twcore::to_string(s.status),
                s.reason.empty() ? "" : ": ", s.reason.c_str());
  }
  std::vector<PrintedRow> rows;
  for (const auto& m : r.methods) {
    PrintedRow p;
    p.labels = {std::to_string(m.n_slits), std::to_string(m.n_pairs)};
    p.method = m.name;
    p.omega_p = m.omega_p;
    p.omega_err = m.omega_err;
    p.omega_err_method = m.omega_err_method;
    p.status = twcore::to_string(m.status);
    p.reason = m.reason;
    rows.push_back(p);
  }
  print_result_table(stdout, {"n_slits", "n_pairs"}, rows, false, rows.size(), rows.size(), "");
  if (r.two_pattern.omega_inner && r.two_pattern.omega_outer)
    std::printf("two patterns: inner %.4f, outer %.4f km/s/kpc, break at %.2f\" (%s)\n",
                *r.two_pattern.omega_inner, *r.two_pattern.omega_outer,
                r.two_pattern.break_offset_arcsec.value_or(0.0),
                r.two_pattern.preferred ? "preferred over one line by BIC" : "one line suffices by BIC");
}

void run_measure(const MeasureArgs& a) {
  twcore::FitsReadOptions fo = a.fits;
  fo.incl_deg = a.incl_deg;
  fo.pa_disk_deg = a.pa_deg;
  fo.spaxel_arcsec = a.spaxel_arcsec;
  fo.distance_mpc = a.distance_mpc;
  const twcore::MapSet maps = twcore::read_maps(a.maps, fo);
  if (!maps.geometry.incl_deg) {
    throw twcore::InputError(a.maps + ": no inclination: the file has no INCL card; give --incl DEG");
  }
  const twcore::TwOptions options = tw_options(a, maps);
  const twcore::TwResult result = twcore::measure_tw(maps, options);
  std::optional<twcore::PaDiagnostic> pa;
  if (a.pa_scan) pa = twcore::pa_diagnostic(maps, options);

  // Every table is complete before anything is written; each file goes
  // through a temporary name.
  const twcore::CsvTable results = twcore::results_table(result);
  const twcore::CsvTable slits = twcore::slits_table(result);
  const std::string pa_text = pa ? twcore::pa_scan_table(*pa).to_string() : std::string();
  const std::filesystem::path dir(a.out);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw twcore::InputError(a.out + ": cannot create the output directory: " + ec.message());
  print_result(a.maps, result);
  slits.write(dir / "slits.csv");
  if (pa) twcore::write_text_atomically(dir / "pa_scan.csv", pa_text);
  results.write(dir / "results.csv");
  std::printf("wrote %s, %s%s\n", (dir / "results.csv").c_str(), (dir / "slits.csv").c_str(),
              pa ? (", " + (dir / "pa_scan.csv").string()).c_str() : "");
}

}  // namespace

void add_measure_command(CLI::App& app) {
  auto args = std::make_shared<MeasureArgs>();
  auto* cmd = app.add_subcommand(
      "measure", "Measure bar pattern speeds (TW, TW averaging/fitting, MK) on a FITS map set");
  cmd->add_option("maps", args->maps, "FITS map set (twmock mock or a real data product)")->required();
  cmd->add_option("--out", args->out, "output directory for results.csv and slits.csv")
      ->capture_default_str();
  cmd->add_option("--incl", args->incl_deg, "inclination [deg] (overrides the INCL card)");
  cmd->add_option("--pa", args->pa_deg,
                  "disk PA from Y_grid [deg] (overrides the PA card; 90 = major axis on X)");
  cmd->add_option("--spaxel", args->spaxel_arcsec, "spaxel size [arcsec] (overrides SPAXSIZE)");
  cmd->add_option("--distance", args->distance_mpc, "distance [Mpc] (overrides DISTMPC)");
  cmd->add_option("--slit-width", args->slit_width_arcsec, "slit width [arcsec]")->capture_default_str();
  cmd->add_option("--half-length", args->half_length_kpc, "slit half-length [kpc]")->capture_default_str();
  cmd->add_option("--footprint", args->footprint, "auto, aligned, irregular or exact")->capture_default_str();
  cmd->add_option("--methods", args->methods, "tw_average, tw_fit, mk (comma-separated)")->delimiter(',');
  cmd->add_option("--slits", args->slits, "inner or all")->capture_default_str();
  cmd->add_option("--offsets", args->offsets_arcsec, "explicit slit offsets [arcsec] (comma-separated)")
      ->delimiter(',');
  cmd->add_option("--n-pairs", args->n_pairs, "number of slit pairs (0 = as many as fit)")
      ->capture_default_str();
  cmd->add_option("--bar-half-length", args->bar_half_length_kpc,
                  "bar half-length [kpc] for inner slits (0 = data-driven)")
      ->capture_default_str();
  cmd->add_option("--phi-bar", args->phi_bar_deg,
                  "bar angle in the disk plane [deg] (default: header, else measured)");
  cmd->add_option("--xc-vsys", args->xc_vsys,
                  "Xc/Vsys: light (Xc from the light, Vsys by least squares), paper_box, fixed")
      ->capture_default_str();
  cmd->add_flag("--no-xc-vsys-fit", args->no_xc_vsys_fit, "keep Xc = Vsys = 0 (same as --xc-vsys fixed)");
  cmd->add_option("--omega-err", args->omega_err,
                  "error bar: auto, scatter, pair_jackknife, slit_bootstrap, monte_carlo")
      ->capture_default_str();
  cmd->add_option("--min-pairs", args->min_pairs, "fewer independent slit pairs: flagged")
      ->capture_default_str();
  cmd->add_option("--bar-ellipticity", args->bar_ellipticity, "bar 1 - b/a for the inner slits")
      ->capture_default_str();
  cmd->add_option("--bootstrap", args->n_bootstrap, "bootstrap resamples of the slits");
  cmd->add_option("--monte-carlo", args->n_monte_carlo,
                  "Monte Carlo realisations (noise, PA, centre, inclination); run with error maps or a --sigma-*")
      ->capture_default_str();
  cmd->add_option("--sigma-pa", args->sigma_pa_deg, "PA uncertainty [deg] for Monte Carlo");
  cmd->add_option("--sigma-centre", args->sigma_centre_arcsec, "centre uncertainty [arcsec] for Monte Carlo");
  cmd->add_option("--sigma-incl", args->sigma_incl_deg, "inclination uncertainty [deg] for Monte Carlo");
  cmd->add_option("--seed", args->seed, "random seed of bootstrap and Monte Carlo")->capture_default_str();
  cmd->add_flag("--pa-scan", args->pa_scan,
                "also write pa_scan.csv: the PA diagnostic for dPA = -10..10 deg");
  cmd->add_option("--flux-ext", args->fits.flux_ext, "EXTNAME of the flux map")->capture_default_str();
  cmd->add_option("--vel-ext", args->fits.velocity_ext, "EXTNAME of the velocity map")->capture_default_str();
  cmd->add_option("--sigma-ext", args->fits.dispersion_ext, "EXTNAME of the dispersion map ('' = none)")
      ->capture_default_str();
  cmd->add_option("--flux-err-ext", args->fits.flux_err_ext, "EXTNAME of the flux error map ('' = none)")
      ->capture_default_str();
  cmd->add_option("--binid-ext", args->fits.binid_ext, "EXTNAME of the bin ids ('' = none)")
      ->capture_default_str();
  cmd->add_option("--cube-ext", args->fits.cube_ext, "EXTNAME of the LOSVD cube ('' = none)")
      ->capture_default_str();
  cmd->add_option("--flux-plane", args->fits.flux_plane, "plane of a 3-D flux extension (0-based)");
  cmd->add_option("--vel-plane", args->fits.velocity_plane, "plane of a 3-D velocity extension (0-based)");
  cmd->callback([args] { run_measure(*args); });
}

}  // namespace pipelines::cli
