#pragma once
// Header cards of the twmock FITS layout (docs/FORMATS.md), and typed,
// status-checked reads and writes of single cards.
#include <optional>
#include <string>

#include "fits/fits_handle.hpp"

namespace twcore::detail {

// Card names, written once here.
namespace card {
inline constexpr const char* phi_bar = "PHIBAR";      // deg, true bar angle in the disk plane
inline constexpr const char* incl = "INCL";           // deg, assumed inclination (used by TW)
inline constexpr const char* incl_true = "INCLTRUE";  // deg, inclination the mock was made with
inline constexpr const char* pa = "PA";               // deg, assumed disk PA from Y_grid
inline constexpr const char* pa_true = "PATRUE";      // deg, PA the mock was made with
inline constexpr const char* dpa = "DPA";             // deg, PA error put into the mock
inline constexpr const char* seeing = "SEEING";       // arcsec, PSF FWHM
inline constexpr const char* spaxel = "SPAXSIZE";     // arcsec
inline constexpr const char* distance = "DISTMPC";    // Mpc
inline constexpr const char* n_particles = "NPART";
inline constexpr const char* omega_true = "OMEGATRU";  // km/s/kpc
inline constexpr const char* n_bins = "NBINS";
inline constexpr const char* bunit = "BUNIT";
inline constexpr const char* flux_unit = "FLUXUNIT";    // MapSet::flux_unit as written
inline constexpr const char* spaxel_area = "SPAXAREA";  // arcsec^2, when BUNIT is per spaxel
inline constexpr const char* extname = "EXTNAME";
}  // namespace card

void write_double(const FitsHandle& f, const char* key, double value, const char* comment);
void write_long(const FitsHandle& f, const char* key, long long value, const char* comment);
// Throws InputError if the value is longer than a card holds or not printable ASCII.
void write_string(const FitsHandle& f, const char* key, const std::string& value, const char* comment);

// Reads a card of the current HDU (named `hdu` in messages); nullopt if absent,
// InputError if present with a value of the wrong type.
std::optional<double> read_double(const FitsHandle& f, const char* key, const std::string& hdu);
std::optional<long long> read_long(const FitsHandle& f, const char* key, const std::string& hdu);
std::optional<std::string> read_string(const FitsHandle& f, const char* key, const std::string& hdu);

}  // namespace twcore::detail
