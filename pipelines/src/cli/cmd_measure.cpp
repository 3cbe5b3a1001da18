// twmock measure MAPS: the TW method on an existing map set, a twmock mock or
// a real survey product (MaNGA DAP MAPS, GIST/nGIST, PHANGS-MUSE; layout
// detected by content), with the geometry given as an astronomer gives it
// (sky PA, RA/Dec centre, distance, systemic velocity). A table on stdout and
// DIR/results.csv + DIR/slits.csv (docs/TW_METHOD.md "twmock measure",
// docs/REAL_DATA.md). --config FILE takes a config's tw: section; every flag
// maps one to one onto a key of it and overrides it.
#include <fmt/core.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "campaign/runner_detail.hpp"
#include "cli/commands.hpp"
#include "cli/result_table.hpp"
#include "pipelines/config_loader.hpp"
#include "pipelines/config_value.hpp"
#include "pipelines/output_columns.hpp"
#include "twcore/csv_table.hpp"
#include "twcore/error.hpp"
#include "twcore/fits_io.hpp"
#include "twcore/pa_diagnostic.hpp"
#include "twcore/slits.hpp"
#include "twcore/survey_maps.hpp"
#include "twcore/tw_method.hpp"
#include "twcore/tw_tables.hpp"
#include "twmock_version.hpp"

namespace pipelines::cli {

namespace {

// Each TW flag and the tw: key it sets (one to one).
struct TwFlags {
  std::optional<std::string> slit_width;  // with a unit: 1.2, 3spx, 0.6kpc
  std::optional<double> half_length_kpc;
  std::optional<std::string> footprint;  // auto, aligned, irregular, exact
  std::vector<std::string> methods;
  std::optional<std::string> slits;
  std::vector<double> offsets_arcsec;
  std::optional<int> n_pairs;
  std::optional<double> bar_half_length_kpc;
  std::optional<double> phi_bar_deg;
  std::optional<double> bar_ellipticity;
  std::optional<std::string> xc_vsys;  // light, paper_box, fixed
  bool no_xc_vsys_fit = false;
  std::optional<std::string> omega_err;  // auto, scatter, pair_jackknife, slit_bootstrap, monte_carlo
  std::optional<int> min_pairs;
  std::optional<int> n_bootstrap, n_monte_carlo;
  std::optional<double> sigma_pa_deg, sigma_centre_arcsec, sigma_incl_deg;
  std::optional<unsigned long long> seed;
  bool pa_scan = false;
};

struct MeasureArgs {
  std::string maps;
  std::string out = ".";
  std::string config;
  std::string layout = "auto";
  std::string table_format = "csv";
  std::string line;
  std::vector<int> mask_bits;
  std::optional<double> incl_deg, pa_deg, pa_grid_deg, spaxel_arcsec, distance_mpc, vsys_kms;
  std::vector<double> centre, centre_pix;
  TwFlags tw;
  // Layout `user`: extension names and planes.
  std::optional<std::string> flux_ext, vel_ext, sigma_ext, flux_err_ext, vel_err_ext, mask_ext, binid_ext,
      cube_ext;
  std::optional<int> flux_plane, vel_plane;
  bool ivar = false;
};

// The flag of each library option and tw: key, for messages.
const std::map<std::string, std::string> option_flags = {{"flux_ext", "--flux-ext"},
                                                         {"velocity_ext", "--vel-ext"},
                                                         {"dispersion_ext", "--sigma-ext"},
                                                         {"flux_err_ext", "--flux-err-ext"},
                                                         {"velocity_err_ext", "--vel-err-ext"},
                                                         {"mask_ext", "--mask-ext"},
                                                         {"binid_ext", "--binid-ext"},
                                                         {"cube_ext", "--cube-ext"},
                                                         {"flux_plane", "--flux-plane"},
                                                         {"velocity_plane", "--vel-plane"},
                                                         {"mask_plane", "--vel-plane"},
                                                         {"binid_plane", "the layout's BINID channel"},
                                                         {"errors_are_ivar", "--ivar"},
                                                         {"spaxel_arcsec", "--spaxel"},
                                                         {"distance_mpc", "--distance"},
                                                         {"pa_disk_deg", "--pa-grid"},
                                                         {"sky_pa_deg", "--pa"},
                                                         {"centre_sky", "--centre"},
                                                         {"centre_pix", "--centre-pix"},
                                                         {"centre_x_pix", "--centre-pix"},
                                                         {"centre_y_pix", "--centre-pix"},
                                                         {"vsys_kms", "--vsys"},
                                                         {"incl_deg", "--incl"},
                                                         {"line", "--line"},
                                                         {"mask_bits", "--mask-bits"},
                                                         {"layout", "--layout"}};

const std::map<std::string, std::string> tw_key_flags = {
    {"slit_width_arcsec", "--slit-width"},
    {"half_length_kpc", "--half-length"},
    {"footprint", "--footprint"},
    {"methods", "--methods"},
    {"slits", "--slits"},
    {"slit_offsets_arcsec", "--offsets"},
    {"n_slit_pairs", "--n-pairs"},
    {"bar_half_length_kpc", "--bar-half-length"},
    {"phi_bar_deg", "--phi-bar"},
    {"bar_ellipticity", "--bar-ellipticity"},
    {"xc_vsys.mode", "--xc-vsys"},
    {"uncertainty.omega_err", "--omega-err"},
    {"uncertainty.min_pairs", "--min-pairs"},
    {"uncertainty.n_bootstrap", "--bootstrap"},
    {"uncertainty.n_monte_carlo", "--monte-carlo"},
    {"uncertainty.sigma_pa_deg", "--sigma-pa"},
    {"uncertainty.sigma_centre_arcsec", "--sigma-centre"},
    {"uncertainty.sigma_incl_deg", "--sigma-incl"},
    {"uncertainty.seed", "--seed"}};

std::string cell(const std::optional<double>& v, const char* format = "{:.4f}") {
  return v ? fmt::format(fmt::runtime(format), *v) : std::string("-");
}

// Where each tw: value came from: a flag the user typed, the config, or the default.
struct TwSetup {
  twcore::TwOptions options;
  twcore::PaScanOptions pa_scan_range;
  bool pa_scan = false;
  std::map<std::string, std::string> from_flag;  // tw key -> flag
  std::string config_label;                      // "FILE: tw" or ""
  bool footprint_auto = true;
  std::optional<std::string> slit_width_text;
  bool slit_width_from_config = false;
  bool methods_given = false;  // by --methods or the config file
};

TwSetup tw_setup(const MeasureArgs& a) {
  TwSetup s;
  if (!a.config.empty()) {
    const CampaignConfig config = load_campaign_config(std::filesystem::path(a.config), {});
    for (const auto& axis : config.axes) {
      if (axis.path.rfind("tw.", 0) == 0) {
        throw twcore::ConfigError(a.config + ": " + axis.path + " is a sweep of " +
                                  std::to_string(axis.values.size()) +
                                  " values: twmock measure takes one value");
      }
    }
    s.options = config.base.tw;
    s.pa_scan = config.base.pa_scan.enabled;
    s.pa_scan_range = config.base.pa_scan.range;
    s.config_label = a.config + ": tw";
    // Keys the file sets itself (a default width is chosen for the grid otherwise).
    const YAML::Node root = YAML::LoadFile(a.config);
    s.slit_width_from_config = root["tw"] && root["tw"]["slit_width_arcsec"];
    s.footprint_auto = !(root["tw"] && root["tw"]["footprint"]);
    s.methods_given = root["tw"] && root["tw"]["methods"];
  }
  const TwFlags& f = a.tw;
  twcore::TwOptions& o = s.options;
  auto mark = [&](const char* key) { s.from_flag[key] = tw_key_flags.at(key); };
  auto set = [&](auto& field, const auto& value, const char* key) {
    field = value;
    mark(key);
  };
  if (!f.methods.empty()) {
    o.methods.clear();
    for (const auto& m : f.methods) o.methods.push_back(twcore::parse_enum<twcore::TwMethod>(m, "--methods"));
    mark("methods");
    s.methods_given = true;
  }
  if (f.slit_width) {
    s.slit_width_text = f.slit_width;
    mark("slit_width_arcsec");
  }
  if (f.half_length_kpc) set(o.half_length_kpc, *f.half_length_kpc, "half_length_kpc");
  if (!f.offsets_arcsec.empty()) {
    o.slits = twcore::SlitSelection::list;
    o.slit_offsets_arcsec = f.offsets_arcsec;
    mark("slit_offsets_arcsec");
  } else if (f.slits) {
    // By name: inner or all (a list is given as --offsets).
    if (!twcore::lookup_enum(*f.slits, o.slits) || o.slits == twcore::SlitSelection::list)
      throw twcore::ConfigError("--slits " + *f.slits + ": expected inner or all");
    mark("slits");
  }
  if (f.n_pairs) set(o.n_slit_pairs, *f.n_pairs, "n_slit_pairs");
  if (f.bar_half_length_kpc) set(o.bar_half_length_kpc, *f.bar_half_length_kpc, "bar_half_length_kpc");
  if (f.phi_bar_deg) set(o.phi_bar_deg, f.phi_bar_deg, "phi_bar_deg");
  if (f.footprint) {
    mark("footprint");
    s.footprint_auto = *f.footprint == "auto";
    if (!s.footprint_auto && !twcore::lookup_enum(*f.footprint, o.footprint))
      throw twcore::ConfigError("--footprint " + *f.footprint + ": expected auto, " +
                                twcore::join_names(twcore::canonical_names<twcore::SlitFootprint>()));
  }
  if (f.bar_ellipticity) set(o.bar_ellipticity, *f.bar_ellipticity, "bar_ellipticity");
  if (f.xc_vsys) {
    set(o.xc_vsys.mode, twcore::parse_enum<twcore::XcVsysMode>(*f.xc_vsys, "--xc-vsys"), "xc_vsys.mode");
  }
  if (f.no_xc_vsys_fit) {
    if (f.xc_vsys && *f.xc_vsys != "fixed")
      throw twcore::ConfigError("--no-xc-vsys-fit contradicts --xc-vsys " + *f.xc_vsys);
    o.xc_vsys.mode = twcore::XcVsysMode::fixed;
    o.xc_vsys.xc_pc = 0.0;
    o.xc_vsys.vsys_kms = 0.0;
    s.from_flag["xc_vsys.mode"] = "--no-xc-vsys-fit";
  }
  if (f.omega_err) {
    // The estimates twcore computes itself; the particle ones need a simulation (twmock run).
    using twcore::ErrorMethod;
    constexpr ErrorMethod measured[] = {ErrorMethod::automatic, ErrorMethod::scatter,
                                        ErrorMethod::pair_jackknife, ErrorMethod::slit_bootstrap,
                                        ErrorMethod::monte_carlo};
    ErrorMethod e{};
    if (!twcore::lookup_enum(*f.omega_err, e) ||
        std::find(std::begin(measured), std::end(measured), e) == std::end(measured))
      throw twcore::ConfigError("--omega-err " + *f.omega_err + ": expected " +
                                twcore::join_names(twcore::canonical_names<ErrorMethod>(measured)) +
                                " (the particle resamplings need the simulation: twmock run)");
    set(o.uncertainty.omega_err, e, "uncertainty.omega_err");
  }
  if (f.min_pairs) set(o.uncertainty.min_pairs, *f.min_pairs, "uncertainty.min_pairs");
  if (f.n_bootstrap) set(o.uncertainty.n_bootstrap, *f.n_bootstrap, "uncertainty.n_bootstrap");
  if (f.n_monte_carlo) set(o.uncertainty.n_monte_carlo, *f.n_monte_carlo, "uncertainty.n_monte_carlo");
  if (f.sigma_pa_deg) set(o.uncertainty.sigma_pa_deg, *f.sigma_pa_deg, "uncertainty.sigma_pa_deg");
  if (f.sigma_centre_arcsec)
    set(o.uncertainty.sigma_centre_arcsec, *f.sigma_centre_arcsec, "uncertainty.sigma_centre_arcsec");
  if (f.sigma_incl_deg) set(o.uncertainty.sigma_incl_deg, *f.sigma_incl_deg, "uncertainty.sigma_incl_deg");
  if (f.seed) set(o.uncertainty.seed, *f.seed, "uncertainty.seed");
  if (f.pa_scan) s.pa_scan = true;
  return s;
}

// A ConfigError from TwOptions::validate or the slit layout names "tw.<key> =
// value" or "tw.<key>"; say it as the user typed it: the flag, or FILE: tw.<key>.
[[noreturn]] void rethrow_as_typed(const twcore::ConfigError& e, const TwSetup& s) {
  std::string msg = e.what();
  const std::string prefix = "tw.";
  const auto at = msg.find(prefix);
  if (at != std::string::npos) {
    std::size_t end = at + prefix.size();
    while (end < msg.size() && msg[end] != ' ' && msg[end] != ':' && msg[end] != '=') ++end;
    const std::string key = msg.substr(at + prefix.size(), end - at - prefix.size());
    const auto flag = s.from_flag.find(key);
    if (flag != s.from_flag.end()) {
      std::size_t value_end = end;
      if (msg.compare(end, 3, " = ") == 0) value_end = end + 3;
      msg = msg.substr(0, at) + flag->second + (value_end > end ? " " : "") + msg.substr(value_end);
    } else if (!s.config_label.empty()) {
      msg = msg.substr(0, at) + s.config_label.substr(0, s.config_label.size() - 2) + msg.substr(at);
    }
  }
  throw twcore::ConfigError(msg);
}

twcore::SurveyReadOptions read_options(const MeasureArgs& a, const twcore::TwOptions& tw) {
  twcore::SurveyReadOptions r;
  r.fits.option_names = option_flags;
  const bool user_ext = a.flux_ext || a.vel_ext || a.sigma_ext || a.flux_err_ext || a.vel_err_ext ||
                        a.mask_ext || a.binid_ext || a.cube_ext || a.flux_plane || a.vel_plane || a.ivar;
  if (a.layout != "auto") r.layout = twcore::parse_layout(a.layout, "--layout");
  if (user_ext) {
    if (r.layout && *r.layout != twcore::MapLayout::user) {
      throw twcore::ConfigError(
          "--flux-ext, --vel-ext and the other extension flags name the maps of --layout "
          "user; --layout " +
          a.layout + " knows its own extensions");
    }
    r.layout = twcore::MapLayout::user;
  }
  twcore::FitsReadOptions& fo = r.fits;
  if (a.flux_ext) fo.flux_ext = *a.flux_ext;
  if (a.vel_ext) fo.velocity_ext = *a.vel_ext;
  if (a.sigma_ext) fo.dispersion_ext = *a.sigma_ext;
  if (a.flux_err_ext) fo.flux_err_ext = *a.flux_err_ext;
  if (a.vel_err_ext) fo.velocity_err_ext = *a.vel_err_ext;
  if (a.mask_ext) fo.mask_ext = *a.mask_ext;
  if (a.binid_ext) fo.binid_ext = *a.binid_ext;
  if (a.cube_ext) fo.cube_ext = *a.cube_ext;
  if (a.flux_plane) fo.flux_plane = *a.flux_plane;
  if (a.vel_plane) fo.velocity_plane = *a.vel_plane;
  if (a.ivar) fo.errors_are_ivar = true;
  r.line = a.line;
  r.mask_bits = a.mask_bits;
  r.incl_deg = a.incl_deg;
  r.sky_pa_deg = a.pa_deg;
  r.pa_disk_deg = a.pa_grid_deg;
  r.spaxel_arcsec = a.spaxel_arcsec;
  r.distance_mpc = a.distance_mpc;
  r.vsys_kms = a.vsys_kms;
  auto pair = [](const std::vector<double>& v, const char* flag, const char* what) {
    if (v.size() != 2) {
      throw twcore::ConfigError(std::string(flag) + ": expected two comma-separated numbers " + what +
                                ", got " + std::to_string(v.size()));
    }
  };
  if (!a.centre.empty()) {
    pair(a.centre, "--centre", "RA,DEC (deg)");
    r.centre_sky = twcore::SkyCoord{a.centre[0], a.centre[1]};
  }
  if (!a.centre_pix.empty()) {
    pair(a.centre_pix, "--centre-pix", "X,Y (0-based pixels)");
    r.centre_pix = twcore::PixelPoint{a.centre_pix[0], a.centre_pix[1]};
  }
  // The TW fit's Vsys range: velocities whose zero point is off by more are
  // shifted by the reader's estimate first.
  r.vsys_tolerance_kms = std::min(std::fabs(tw.xc_vsys.vsys_min_kms), std::fabs(tw.xc_vsys.vsys_max_kms));
  return r;
}

void print_geometry(const std::string& name, const twcore::SurveyMaps& s, const twcore::TwOptions& o,
                    const std::string& width_note, const std::string& footprint_note) {
  const auto& g = s.maps.geometry;
  std::printf("%s: layout %s: %s\n", name.c_str(), twcore::to_string(s.layout), s.description.c_str());
  std::printf("centre: pixel (%.3f, %.3f)", g.centre_x_pix, g.centre_y_pix);
  if (s.centre_sky) std::printf(", RA %.6f Dec %.6f deg", s.centre_sky->ra_deg, s.centre_sky->dec_deg);
  std::printf(" (%s)\n", s.centre_source.c_str());
  std::printf("PA: PA_disk %.3f deg on the grid", g.pa_disk_deg);
  if (s.sky_pa_deg) std::printf(", %.3f deg on the sky (receding half, N through E)", *s.sky_pa_deg);
  std::printf(" (%s)\n", s.pa_source.c_str());
  std::printf("spaxel %.4g\", distance %.4g Mpc (%s)\n", g.spaxel_arcsec, g.distance_mpc,
              s.distance_source.c_str());
  std::printf("Vsys subtracted: %.3f km/s (%s)\n", s.vsys_kms, s.vsys_source.c_str());
  std::printf("masked spaxels: %d of %zu\n", s.n_masked, s.maps.flux.size());
  for (const auto& n : s.notes) std::printf("note: %s\n", n.c_str());
  std::printf("slits: width %.4g\" (%.3g spaxels)%s, footprint %s%s\n", o.slit_width_arcsec,
              o.slit_width_arcsec / g.spaxel_arcsec, width_note.c_str(), twcore::to_string(o.footprint),
              footprint_note.c_str());
}

void print_result(const twcore::TwResult& r) {
  std::printf("i = %g deg, PA_disk = %g deg, footprint %s, %zu slits\n", r.incl_deg, r.pa_disk_deg,
              twcore::to_string(r.footprint), r.slits.size());
  std::printf("inner slits: %s\n", r.inner_rule.c_str());
  std::printf("Xc = %.4f kpc, Vsys = %.3f km/s (%s%s%s)\n", r.xc_vsys.xc_kpc, r.xc_vsys.vsys_kms,
              twcore::to_string(r.xc_vsys.status), r.xc_vsys.reason.empty() ? "" : ": ",
              r.xc_vsys.reason.text().c_str());
  std::printf("%4s %9s %5s %9s %9s %10s %8s  %s\n", "slit", "off[\"]", "inner", "<X>[kpc]", "<V>[km/s]",
              "Omega_p", "conv", "status");
  int k = 0;
  for (const auto& s : r.slits) {
    std::printf("%4d %9.3f %5s %9s %9s %10s %8s  %s%s%s\n", k++, s.spec.offset_arcsec, s.inner ? "yes" : "no",
                cell(s.x_mean_kpc).c_str(), cell(s.v_mean_kms, "{:.3f}").c_str(), cell(s.omega_p).c_str(),
                cell(s.converge_dist_kpc, "{:.2f}").c_str(), twcore::to_string(s.status),
                s.reason.empty() ? "" : ": ", s.reason.text().c_str());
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
    p.reason = m.reason.text();
    rows.push_back(p);
  }
  print_result_table(stdout, {"n_slits", "n_pairs"}, rows, false, rows.size(), rows.size(), "");
  if (r.two_pattern.omega_inner && r.two_pattern.omega_outer)
    std::printf("two patterns: inner %.4f, outer %.4f km/s/kpc, break at %.2f\" (%s)\n",
                *r.two_pattern.omega_inner, *r.two_pattern.omega_outer,
                r.two_pattern.break_offset_arcsec.value_or(0.0),
                r.two_pattern.preferred ? "preferred over one line by BIC" : "one line suffices by BIC");
}

// results.csv: twcore::results_table with the geometry actually used as
// columns of every row (the map's, the same for every method), the file-frame
// Vsys being what the reader subtracted + the TW estimate's Vsys.
twcore::CsvTable results_with_geometry(const twcore::TwResult& r, const twcore::SurveyMaps& s) {
  const auto& g = s.maps.geometry;
  return twcore::results_table(
      r,
      {"layout", "pa_sky_deg", "pa_disk_deg", "incl_deg", "centre_x_pix", "centre_y_pix", "centre_ra_deg",
       "centre_dec_deg", "spaxel_arcsec", "distance_mpc", "vsys_subtracted_kms", "vsys_file_kms", "n_masked"},
      {twcore::to_string(s.layout), s.sky_pa_deg, g.pa_disk_deg, r.incl_deg, g.centre_x_pix, g.centre_y_pix,
       s.centre_sky ? std::optional<double>(s.centre_sky->ra_deg) : std::nullopt,
       s.centre_sky ? std::optional<double>(s.centre_sky->dec_deg) : std::nullopt, g.spaxel_arcsec,
       g.distance_mpc, s.vsys_kms, s.vsys_kms + r.xc_vsys.vsys_kms, s.n_masked});
}

// DIR/manifest.json: what made the measurement, for twmock report
// (docs/OUTPUTS.md, "twmock measure outputs"). The command as given
// (/proc/self/cmdline: every option, in its order).
std::string measure_manifest(const MeasureArgs& a, const std::string& start, double seconds,
                             const std::vector<std::string>& outputs) {
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  std::string raw((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>()), command;
  for (std::size_t k = 0, n; k < raw.size(); k = n + 1) {
    n = raw.find('\0', k);
    if (n == std::string::npos) n = raw.size();
    const std::string arg = raw.substr(k, n - k);
    const bool plain = !arg.empty() && arg.find_first_of(" '\"\\$`;&|<>*?()[]{}") == std::string::npos;
    command += (command.empty() ? "" : " ") + (plain ? arg : "'" + arg + "'");
  }
  std::string j = "{\n  \"program\": \"twmock measure\",\n";
  j += "  \"version\": " + json_quote(TWMOCK_VERSION) + ",\n";
  j += "  \"git_hash\": " + json_quote(TWMOCK_GIT_HASH) + ",\n";
  j += "  \"command\": " + json_quote(command) + ",\n";
  j += "  \"maps\": " + json_quote(a.maps) + ",\n";
  j += "  \"machine\": " + json_quote(detail::machine_text()) + ",\n";
  j += "  \"start_time\": " + json_quote(start) + ",\n";
  j += "  \"end_time\": " + json_quote(detail::utc_now_iso8601()) + ",\n";
  j += "  \"wall_seconds\": " + config_text(seconds) + ",\n  \"outputs\": [";
  for (std::size_t k = 0; k < outputs.size(); ++k) j += (k ? ", " : "") + json_quote(outputs[k]);
  return j + "]\n}\n";
}

void run_measure(const MeasureArgs& a) {
  const std::string start_time = detail::utc_now_iso8601();
  const auto start = std::chrono::steady_clock::now();
  TwSetup setup = tw_setup(a);
  const twcore::SurveyMaps survey = twcore::read_survey_maps(a.maps, read_options(a, setup.options));
  const twcore::MapSet& maps = survey.maps;
  if (!maps.geometry.incl_deg) {
    throw twcore::InputError(
        a.maps + ": no inclination" +
        std::string(survey.layout == twcore::MapLayout::twmock ? ": the file has no INCL card" : "") +
        "; give --incl DEG");
  }
  twcore::TwOptions& o = setup.options;
  std::string width_note, footprint_note;
  if (!setup.methods_given) o.methods = twcore::default_methods(maps);
  try {
    if (setup.slit_width_text) {
      o.slit_width_arcsec =
          twcore::parse_slit_width_arcsec(*setup.slit_width_text, maps.geometry, "--slit-width");
    } else if (!setup.slit_width_from_config) {
      o.slit_width_arcsec = twcore::default_slit_width_arcsec(maps.geometry.spaxel_arcsec);
      width_note = " (default: the whole number of spaxels nearest 1.2\")";
    }
    if (setup.footprint_auto) {
      o.footprint = twcore::default_footprint(maps, o.slit_width_arcsec, setup.pa_scan);
      const bool tiles = twcore::aligned_footprint_tiles(maps, o.slit_width_arcsec);
      footprint_note += !tiles          ? " (auto: whole rows do not tile these slits)"
                        : setup.pa_scan ? " (auto: the PA scan turns the slits off the rows)"
                                        : " (auto: whole spaxel rows tile)";
    }
    o.validate("tw");
  } catch (const twcore::ConfigError& e) {
    rethrow_as_typed(e, setup);
  }
  twcore::TwResult result;
  std::optional<twcore::PaDiagnostic> pa;
  try {
    result = twcore::measure_tw(maps, o);
    if (setup.pa_scan) pa = twcore::pa_diagnostic(maps, o, setup.pa_scan_range);
  } catch (const twcore::ConfigError& e) {
    rethrow_as_typed(e, setup);
  }

  // A geometry the data contradict (twcore::SurveyMaps::geometry_flag) flags every row.
  if (!survey.geometry_flag.empty()) {
    for (auto& m : result.methods)
      if (m.status != twcore::TwStatus::undefined)
        twcore::degrade(m.status, m.reason, twcore::TwStatus::flagged, twcore::Reason::survey_geometry,
                        survey.geometry_flag);
  }

  // Every table is complete before anything is written; each file goes
  // through a temporary name.
  const twcore::CsvTable results = results_with_geometry(result, survey);
  const twcore::TableFormat format =
      twcore::parse_enum<twcore::TableFormat>(a.table_format, "--table-format");
  // The tables in write order, results last (manifest.json before it).
  std::vector<std::pair<std::string, twcore::CsvTable>> tables = {{"slits", twcore::slits_table(result)}};
  if (pa) tables.emplace_back("pa_scan", twcore::pa_scan_table(*pa));
  // --methods ...,twr: Omega_p(R) per radial bin (tw.twr.* from --config).
  if (result.radial_tw) tables.emplace_back("radial_tw", twcore::radial_tw_table(*result.radial_tw));
  const std::filesystem::path dir(a.out);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw twcore::InputError(a.out + ": cannot create the output directory: " + ec.message());
  print_geometry(a.maps, survey, o, width_note, footprint_note);
  print_result(result);
  // ECSV: the same rows under a header of the columns' specs (pipelines/output_columns.hpp).
  auto write = [&](const std::string& stem, const twcore::CsvTable& t) {
    const TableFile file = table_file(stem, t.columns(), format);
    t.write(dir / file.name, file.preamble);
    return file.name;
  };
  std::vector<std::string> outputs = {twcore::table_file_name("results", format)};
  for (const auto& [stem, t] : tables) outputs.push_back(write(stem, t));
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  twcore::write_text_atomically(dir / "manifest.json", measure_manifest(a, start_time, seconds, outputs));
  write("results", results);
  std::string paths;
  for (const auto& name : outputs) paths += (paths.empty() ? "" : ", ") + (dir / name).string();
  std::printf("wrote %s\n", paths.c_str());
}

}  // namespace

void add_measure_command(CLI::App& app) {
  auto args = std::make_shared<MeasureArgs>();
  auto* cmd =
      app.add_subcommand("measure",
                         "Measure bar pattern speeds (TW, TW averaging/fitting, MK) on a map set: a twmock "
                         "mock, a MaNGA DAP MAPS file, a GIST/nGIST run, a PHANGS-MUSE MAPS file");
  cmd->add_option("maps", args->maps, "FITS map file, or a GIST run directory")->required();
  cmd->add_option("--out", args->out, "output directory for results.csv and slits.csv")
      ->capture_default_str();
  cmd->add_option("--config", args->config,
                  "YAML config whose tw: section sets the TW options (flags override)");
  cmd->add_option("--layout", args->layout, "auto, twmock, manga-dap, gist, phangs or user")
      ->capture_default_str();
  cmd->add_option("--table-format", args->table_format,
                  "csv, or ecsv: results.ecsv, ... with each column's unit and description (docs/OUTPUTS.md)")
      ->capture_default_str();
  cmd->add_option("--line", args->line, "emission line by the layout's name (DAP: Ha-6564; PHANGS: HA6562)");
  cmd->add_option("--mask-bits", args->mask_bits, "MaNGA DAP mask bits that mask besides DONOTUSE (30)")
      ->delimiter(',');
  cmd->add_option("--incl", args->incl_deg, "inclination [deg] (twmock: overrides the INCL card)");
  cmd->add_option("--pa", args->pa_deg,
                  "PA [deg] of the receding half of the major axis, North through East (through the WCS)");
  cmd->add_option("--pa-grid", args->pa_grid_deg, "PA_disk [deg] on the grid, from +Y_grid towards +X_grid");
  cmd->add_option("--centre", args->centre, "galaxy centre RA,DEC [deg] (through the WCS)")->delimiter(',');
  cmd->add_option("--centre-pix", args->centre_pix, "galaxy centre X,Y [0-based pixels]")->delimiter(',');
  cmd->add_option("--distance", args->distance_mpc,
                  "distance [Mpc] (default: DISTMPC, or the header redshift)");
  cmd->add_option("--vsys", args->vsys_kms, "systemic velocity [km/s] in the file's frame, subtracted");
  cmd->add_option("--spaxel", args->spaxel_arcsec, "spaxel size [arcsec] (default: header or WCS)");
  TwFlags& t = args->tw;
  cmd->add_option(
      "--slit-width", t.slit_width,
      "slit width: arcsec (1.2), spaxels (3spx) or kpc (0.6kpc); default: whole spaxels nearest 1.2\"");
  cmd->add_option("--half-length", t.half_length_kpc, "slit half-length [kpc] (default 10)");
  cmd->add_option("--footprint", t.footprint, "auto, aligned, irregular or exact (default auto)");
  cmd->add_option("--methods", t.methods,
                  "tw_average, tw_fit, mk, twr (comma-separated; default tw_average,tw_fit, and mk when the "
                  "maps carry an LOSVD cube; twr writes radial_tw.csv, its bins from --config's tw.twr)")
      ->delimiter(',');
  cmd->add_option("--slits", t.slits, "inner or all (default inner)");
  cmd->add_option("--offsets", t.offsets_arcsec, "explicit slit offsets [arcsec] (comma-separated)")
      ->delimiter(',');
  cmd->add_option("--n-pairs", t.n_pairs, "number of slit pairs (0 = as many as fit)");
  cmd->add_option("--bar-half-length", t.bar_half_length_kpc,
                  "bar half-length [kpc] for inner slits (0 = data-driven)");
  cmd->add_option("--phi-bar", t.phi_bar_deg,
                  "bar angle in the disk plane [deg] (default: header, else measured)");
  cmd->add_option("--bar-ellipticity", t.bar_ellipticity,
                  "bar ellipticity 1 - b/a for the inner slits (default 0.47; 1 = a thin line)");
  cmd->add_option("--xc-vsys", t.xc_vsys,
                  "Xc/Vsys: light (Xc from the light, Vsys by least squares; default), paper_box, fixed");
  cmd->add_flag("--no-xc-vsys-fit", t.no_xc_vsys_fit, "keep Xc = Vsys = 0 (--xc-vsys fixed at zero)");
  cmd->add_option("--omega-err", t.omega_err,
                  "error bar: auto (default), scatter, pair_jackknife, slit_bootstrap, monte_carlo");
  cmd->add_option("--min-pairs", t.min_pairs, "fewer independent slit pairs: flagged (default 3)");
  cmd->add_option("--bootstrap", t.n_bootstrap, "bootstrap resamples of the slits");
  cmd->add_option("--monte-carlo", t.n_monte_carlo,
                  "Monte Carlo realisations (noise, PA, centre, inclination; default 20, run with error "
                  "maps or a --sigma-*)");
  cmd->add_option("--sigma-pa", t.sigma_pa_deg, "PA uncertainty [deg] for Monte Carlo");
  cmd->add_option("--sigma-centre", t.sigma_centre_arcsec, "centre uncertainty [arcsec] for Monte Carlo");
  cmd->add_option("--sigma-incl", t.sigma_incl_deg, "inclination uncertainty [deg] for Monte Carlo");
  cmd->add_option("--seed", t.seed, "random seed of bootstrap and Monte Carlo");
  cmd->add_flag("--pa-scan", t.pa_scan, "also write pa_scan.csv: the PA diagnostic for dPA = -10..10 deg");
  cmd->add_option("--flux-ext", args->flux_ext, "layout user: EXTNAME of the flux map");
  cmd->add_option("--vel-ext", args->vel_ext, "layout user: EXTNAME of the velocity map");
  cmd->add_option("--sigma-ext", args->sigma_ext, "layout user: EXTNAME of the dispersion map ('' = none)");
  cmd->add_option("--flux-err-ext", args->flux_err_ext, "layout user: EXTNAME of the flux error ('' = none)");
  cmd->add_option("--vel-err-ext", args->vel_err_ext,
                  "layout user: EXTNAME of the velocity error ('' = none)");
  cmd->add_option("--mask-ext", args->mask_ext,
                  "layout user: EXTNAME of the mask, non-zero = masked ('' = none)");
  cmd->add_option("--binid-ext", args->binid_ext, "layout user: EXTNAME of the bin ids ('' = none)");
  cmd->add_option("--cube-ext", args->cube_ext, "layout user: EXTNAME of the LOSVD cube ('' = none)");
  cmd->add_option("--flux-plane", args->flux_plane, "layout user: plane of a 3-D flux extension (0-based)");
  cmd->add_option("--vel-plane", args->vel_plane, "layout user: plane of a 3-D velocity extension (0-based)");
  cmd->add_flag("--ivar", args->ivar, "layout user: the error extensions hold inverse variances");
  cmd->callback([args] { run_measure(*args); });
}

}  // namespace pipelines::cli
