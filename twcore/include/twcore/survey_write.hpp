#pragma once
// A mock written as a survey pipeline writes its products, so that tools made
// for those products (a Marvin-based MaNGA TW code, an nGIST map reader) read
// a mock as they read the survey (docs/OUTPUTS.md, "Maps in survey layouts"):
//  - manga_dap: one MaNGA DAP MAPS file (DR17 data model, DAP 3.1.0);
//  - gist: nGIST's <RUN>_table.fits and <RUN>_KIN_maps.fits;
//  - twmock: twmock's own layout (write_maps, docs/FORMATS.md).
// The survey layouts are sky images, North up and East left (CD1_1 < 0):
// twmock's grid has +X_grid East (sky_wcs.hpp), so their columns run the
// other way (pixel ix of the mock is nx - 1 - ix of the file) and a mock of
// PA_disk is read back with --pa PA_disk (the sky PA of the receding half).
// Only whole-pixel operations: the TW integrals of the two files agree to
// the storage precision (DAP maps are float32, as the DAP writes them).
#include <filesystem>
#include <span>
#include <vector>

#include "twcore/enum_names.hpp"
#include "twcore/fits_io.hpp"
#include "twcore/maps.hpp"

namespace twcore {

enum class WriteLayout { twmock, manga_dap, gist };

inline constexpr EnumName<WriteLayout> write_layout_names[] = {{"twmock", WriteLayout::twmock},
                                                               {"manga_dap", WriteLayout::manga_dap},
                                                               {"gist", WriteLayout::gist},
                                                               {"manga-dap", WriteLayout::manga_dap},
                                                               {"ngist", WriteLayout::gist}};
constexpr std::span<const EnumName<WriteLayout>> enum_names(WriteLayout) { return write_layout_names; }

// The files `layout` writes for `stem` (a path without extension):
// stem.fits; stem-MAPS.fits; stem_table.fits and stem_KIN_maps.fits.
std::vector<std::filesystem::path> layout_files(const std::filesystem::path& stem, WriteLayout layout);

// Writes `maps` as layout_files(stem, layout), all of them or none (temporary
// names renamed when all are complete). The survey layouts need
// options.centre_sky (their WCS is celestial) and a 1-sigma velocity error
// (manga_dap: and flux error) > 0 at every valid spaxel (stored as inverse
// variances: the data models have no value for an exact measurement); gist
// needs one velocity per Voronoi bin. InputError naming what is missing otherwise.
std::vector<std::filesystem::path> write_layout(const MapSet& maps, const std::filesystem::path& stem,
                                                WriteLayout layout, const FitsWriteOptions& options = {});

}  // namespace twcore
