// The preset table of observation.instrument (docs/INSTRUMENTS.md). Numbers
// from Zou et al. Table 1 (instruments: spatial sampling, field of view,
// spectral resolution R) and Table 2 (surveys: field of view in Re,
// velocity resolution sigma, reconstructed FWHM); what the tables do not
// give is taken from the instrument paper named in `source`. Rules where a
// table gives a range or two modes: the highest R / the smallest sigma
// (the mode a kinematic programme would use); no PSF in the table: the
// paper's fiducial 2" seeing (Sect. 4.1; Sect. 4.8 finds TW insensitive to
// seeing up to 5"). Every value is an ordinary key and can be overridden.
#include "pipelines/instrument_presets.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "pipelines/config_schema.hpp"
#include "pipelines/config_value.hpp"
#include "twcore/error.hpp"

namespace pipelines {
namespace {

using twcore::FovShape;
constexpr double c_kms = 299792.458;
constexpr double fiducial_psf = 2.0;  // paper Sect. 4.1 (Fig. 6): 2" seeing

InstrumentPreset table1(const std::string& name, double sampling, FovShape shape, double w, double h,
                        double r, const std::string& source) {
  InstrumentPreset p;
  p.name = name;
  p.kind = "instrument";
  p.source = source;
  p.spaxel_arcsec = sampling;
  p.shape = shape;
  p.width_arcsec = w;
  p.height_arcsec = h;
  p.psf_fwhm_arcsec = fiducial_psf;
  p.sigma_kms = sigma_from_resolution_kms(r);
  return p;
}

InstrumentPreset table2(const std::string& name, double sampling, FovShape shape, double w, double h,
                        std::optional<double> size_re, double psf, double sigma, const std::string& source) {
  InstrumentPreset p;
  p.name = name;
  p.kind = "survey";
  p.source = source;
  p.spaxel_arcsec = sampling;
  p.shape = shape;
  p.width_arcsec = w;
  p.height_arcsec = h;
  p.size_re = size_re;
  p.psf_fwhm_arcsec = psf;
  p.sigma_kms = sigma;
  return p;
}

std::vector<InstrumentPreset> build_table() {
  const FovShape hex = FovShape::hexagon, circ = FovShape::circle, rect = FovShape::rectangle;
  std::vector<InstrumentPreset> t;
  // Table 1: spatial sampling = spaxel, field of view, highest R listed.
  t.push_back(table1("RSS", 0.13, circ, 480.0, 0.0, 9000.0, "Table 1 row RSS (8' field, a circle)"));
  t.push_back(table1("Kyoto3DII", 0.056, rect, 114.0, 114.0, 7000.0, "Table 1 row Kyoto3DII"));
  t.push_back(table1("MUSE", 0.2, rect, 60.0, 60.0, 3000.0, "Table 1 row MUSE"));
  t.push_back(table1("VIMOS", 0.67, rect, 54.0, 54.0, 2500.0, "Table 1 row VIMOS"));
  t.push_back(table1("SAURON", 0.94, rect, 41.0, 33.0, 1500.0, "Table 1 row SAURON"));
  t.push_back(table1("GHaFaS", 0.4, rect, 204.0, 204.0, 20000.0, "Table 1 row GHaFaS"));
  t.push_back(
      table1("WEAVE-mIFU", 1.3, rect, 11.0, 12.0, 20000.0, "Table 1 row WEAVE (mIFU: 1.3\", 11\"x12\")"));
  t.push_back(
      table1("WEAVE-LIFU", 2.6, rect, 78.0, 90.0, 20000.0, "Table 1 row WEAVE (LIFU: 2.6\", 78\"x90\")"));
  t.push_back(
      table1("SAMI", 1.6, circ, 15.0, 0.0, 13000.0,
             "Table 1 row SAMI; a 15\" circle: Bryant et al. 2015, MNRAS 447, 2857 (61-fibre hexabundles)"));
  t.push_back(table1("DensePak", 3.0, rect, 30.0, 45.0, 20000.0, "Table 1 row DensePak"));
  t.push_back(table1("SparsePak", 4.7, rect, 72.0, 71.3, 20000.0, "Table 1 row SparsePak"));
  t.push_back(table1("SITELLE", 0.32, rect, 660.0, 660.0, 10000.0, "Table 1 row SITELLE"));
  t.push_back(table1("PPak", 2.7, hex, 74.0, 0.0, 8000.0,
                     "Table 1 row PPak (74\"x64\"); a hexagon: Kelz et al. 2006, PASP 118, 129"));
  t.push_back(table1("VIRUS-P", 4.3, rect, 102.0, 102.0, 850.0, "Table 1 row VIRUS-P"));
  t.push_back(table1("VIRUS-W", 3.2, rect, 105.0, 75.0, 6800.0, "Table 1 row VIRUS-W"));
  // MaNGA bundles of 19-127 fibres at a 2.5" pitch (2" cores): hexagons of
  // 12.5"-32.5" vertex to vertex (Drory et al. 2015, AJ 149, 77, Table 2).
  const int fibres[] = {19, 37, 61, 91, 127};
  const double sizes[] = {12.5, 17.5, 22.5, 27.5, 32.5};
  for (int k = 0; k < 5; ++k)
    t.push_back(table1("MaNGA-" + std::to_string(fibres[k]), 2.0, hex, sizes[k], 0.0, 2000.0,
                       "Table 1 row MaNGA (12.5\"-32.5\"); bundle of " + std::to_string(fibres[k]) +
                           " fibres: Drory et al. 2015, AJ 149, 77"));
  t.push_back(table1("CHILI", 5.6, rect, 71.0, 65.0, 1900.0, "Table 1 row CHILI"));
  t.push_back(
      table1("FaNTOmM", 1.6, circ, 1020.0, 0.0, 60000.0, "Table 1 row FaNTOmM (17' field, a circle)"));
  t.push_back(table1("SpIOMM", 0.5, rect, 720.0, 720.0, 25000.0, "Table 1 row SpIOMM"));

  // Table 2: field of view (in Re where given), smallest sigma, angular resolution.
  t.push_back(
      table2("MaNGA-primary", 0.5, hex, 1.0, 0.0, 1.5, 2.5, 50.0,
             "Table 2 row MaNGA (>1.5 Re, sigma 50-80, 2.5\"); 0.5\" spaxels of the DRP cubes: Law et al. "
             "2016, AJ 152, 83"));
  t.push_back(table2("MaNGA-secondary", 0.5, hex, 1.0, 0.0, 2.5, 2.5, 50.0,
                     "Table 2 row MaNGA (>2.5 Re); 0.5\" spaxels: Law et al. 2016, AJ 152, 83"));
  t.push_back(
      table2("SAMI-survey", 0.5, circ, 1.0, 0.0, 1.0, 2.2, 30.0,
             "Table 2 row SAMI (>1 Re, sigma 70 blue / 30 red, 2.2\"); 0.5\" spaxels: Sharp et al. 2015, "
             "MNRAS 446, 1551"));
  t.push_back(
      table2("CALIFA", 1.0, hex, 1.0, 0.0, 2.5, 2.4, 85.0,
             "Table 2 row CALIFA (>2.5 Re, sigma 85/150, 2.4\"); PPak hexagon, 1\" spaxels: Sanchez et al. "
             "2012, A&A 538, A8"));
  t.push_back(table2("ATLAS3D", 0.94, rect, 41.0, 33.0, 1.0, fiducial_psf, 105.0,
                     "Table 2 row Atlas3D (~1 Re, sigma 105, no FWHM given); SAURON's 41\"x33\" and 0.94\" "
                     "(Table 1), its half-width at 1 Re"));
  t.push_back(table2("SIGNALS", 0.32, rect, 660.0, 660.0, std::nullopt, 0.8, 60.0,
                     "Table 2 row SIGNALS (11'x11', sigma 60, 0.8\"); SITELLE's 0.32\" (Table 1)"));
  // 0.7 R25: for an exponential disk of Freeman's (1970, ApJ 160, 811)
  // central 21.65 B mag/arcsec^2 and B - R ~ 1, mu(R25) = 25 R lies
  // (25 - 20.65) / 1.086 = 4.0 scale lengths out, 2.4 Re (Re = 1.678 Rd):
  // 0.7 R25 = 1.7 Re.
  t.push_back(table2("VENGA", 4.3, circ, 1.0, 0.0, 1.7, 5.6, 120.0,
                     "Table 2 row VENGA (0.7 R25 = 1.7 Re for a Freeman disk, sigma ~120, 5.6\"); VIRUS-P's "
                     "4.3\" (Table 1)"));
  t.push_back(table2("WEAVE-survey", 2.6, rect, 78.0, 90.0, std::nullopt, fiducial_psf, 15.0,
                     "Table 2 row WEAVE (LIFU 78\"x90\", sigma 15/60, no FWHM given); 2.6\" (Table 1)"));
  return t;
}

const char* const keys[] = {"observation.spaxel_arcsec", "observation.psf.fwhm_arcsec",
                            "observation.noise.velocity_noise_kms", "observation.fov.shape",
                            "observation.fov.width_arcsec", "observation.fov.height_arcsec",
                            "observation.fov.angle_deg",
                            // The slit: the odd number of spaxels nearest the paper's 1.2" (Sect. 3.3),
                            // so that aligned slits tile a mock's grid centred on a spaxel.
                            "tw.slit_width_arcsec", "observation.fov.size_re"};

}  // namespace

double preset_slit_width_arcsec(double spaxel_arcsec) {
  // Rounded to the nearest odd count; a tie (1.2" halfway between two odd
  // widths, as for 0.2" spaxels) to the narrower.
  const double half = std::max(0.0, (1.2 / spaxel_arcsec - 1.0) / 2.0);
  const double n = 2.0 * std::max(0.0, std::ceil(half - 0.5 - 1.0e-9)) + 1.0;
  return n * spaxel_arcsec;
}

double sigma_from_resolution_kms(double resolution) {
  return c_kms / (2.0 * std::sqrt(2.0 * std::numbers::ln2) * resolution);
}

double preset_velocity_noise_kms(double sigma_kms) { return sigma_kms / 10.0; }

const std::vector<InstrumentPreset>& instrument_presets() {
  static const std::vector<InstrumentPreset> table = build_table();
  return table;
}

const InstrumentPreset* find_instrument_preset(const std::string& name) {
  for (const auto& p : instrument_presets())
    if (p.name == name) return &p;
  return nullptr;
}

std::vector<std::string> instrument_preset_names() {
  std::vector<std::string> names;
  for (const auto& p : instrument_presets()) names.push_back(p.name);
  return names;
}

std::vector<std::pair<std::string, ConfigValue>> preset_keys(const InstrumentPreset& p) {
  // A rectangle's height is kept; other shapes have none. Numbers as their
  // 12-digit text reads back, as a config file giving them would set them.
  const double height = p.shape == FovShape::rectangle ? p.height_arcsec : 0.0;
  const auto number = [](double v) { return ConfigValue::make_number(config_rounded(v)); };
  return {{keys[0], number(p.spaxel_arcsec)},
          {keys[1], number(p.psf_fwhm_arcsec)},
          {keys[2], number(preset_velocity_noise_kms(p.sigma_kms))},
          {keys[3], ConfigValue::make_string(twcore::to_string(p.shape))},
          {keys[4], number(p.width_arcsec)},
          {keys[5], number(height)},
          {keys[6], number(0.0)},
          {keys[7], number(preset_slit_width_arcsec(p.spaxel_arcsec))},
          {keys[8], p.size_re ? number(*p.size_re) : ConfigValue::make_null()}};
}

bool preset_sets_key(const std::string& path) {
  return std::find(std::begin(keys), std::end(keys), path) != std::end(keys);
}

void apply_instrument_preset(RunConfig& config, const InstrumentPreset& preset) {
  for (const auto& [key, value] : preset_keys(preset)) {
    if (config.explicit_keys.count(key)) continue;
    const Field* f = find_field(key);
    twcore::require(f != nullptr, "internal: instrument preset key " + key + " is not in the schema");
    f->set(config, value);
  }
}

}  // namespace pipelines
