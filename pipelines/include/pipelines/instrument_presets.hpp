#pragma once
// Instrument and survey presets (docs/INSTRUMENTS.md): the spectrographs of
// Zou et al.'s Table 1 and the surveys of its Table 2, each a set of config
// keys (spatial sampling, field-of-view shape and size, PSF FWHM, velocity
// noise from the velocity resolution). observation.instrument applies one;
// a key the config or --set gives keeps its given value.
#include <optional>
#include <string>
#include <vector>

#include "pipelines/config_value.hpp"
#include "pipelines/run_config.hpp"
#include "twcore/field_of_view.hpp"

namespace pipelines {

struct InstrumentPreset {
  std::string name;    // the observation.instrument value
  std::string kind;    // "instrument" (Table 1) or "survey" (Table 2)
  std::string source;  // the table and row, and any instrument paper a number comes from
  double spaxel_arcsec = 0.0;
  twcore::FovShape shape = twcore::FovShape::none;
  double width_arcsec = 0.0;  // as FieldOfView (for size_re presets: the shape's aspect only)
  double height_arcsec = 0.0;
  std::optional<double> size_re;  // the field in units of Re (Table 2)
  double psf_fwhm_arcsec = 2.0;
  double sigma_kms = 0.0;  // instrumental velocity dispersion
};

// Velocity noise per spaxel from the instrumental dispersion: sigma / 10, the
// velocity error at a continuum S/N of 10 per spaxel (a velocity error scales
// as sigma / (S/N); Cappellari & Emsellem 2004, Sect. 3).
double preset_velocity_noise_kms(double sigma_kms);
// Dispersion of a spectral resolution R = lambda / FWHM: c / (2 sqrt(2 ln 2) R).
double sigma_from_resolution_kms(double resolution);

// Slit width of a preset: the odd number of spaxels nearest the paper's 1.2"
// (Sect. 3.3), so that aligned slits tile a grid centred on a spaxel.
double preset_slit_width_arcsec(double spaxel_arcsec);

const std::vector<InstrumentPreset>& instrument_presets();
const InstrumentPreset* find_instrument_preset(const std::string& name);
std::vector<std::string> instrument_preset_names();

// The keys a preset sets, with their typed values, in schema order.
std::vector<std::pair<std::string, ConfigValue>> preset_keys(const InstrumentPreset& preset);
bool preset_sets_key(const std::string& path);

// Sets the preset's keys on `config`, except those in config.explicit_keys.
void apply_instrument_preset(RunConfig& config, const InstrumentPreset& preset);

}  // namespace pipelines
