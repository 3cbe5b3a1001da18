#pragma once
// Shared by the survey-layout readers (survey_*.cpp): what each layout found
// in its files, before the geometry is resolved (survey_geometry.cpp).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "fits/fits_handle.hpp"
#include "twcore/maps.hpp"
#include "twcore/sky_wcs.hpp"
#include "twcore/survey_maps.hpp"

namespace twcore::detail {

struct LayoutRead {
  MapSet maps;  // planes; geometry at defaults unless said below
  MapLayout layout = MapLayout::user;
  std::string where;        // the file (or run) named in messages
  std::string description;  // what was read
  std::optional<CelestialWcs> wcs;
  std::optional<SkyCoord> object;    // the galaxy's sky position from the header
  std::string object_source;         // "OBJRA/OBJDEC"
  std::optional<PixelPoint> centre;  // the layout's own centre (GIST ORIGIN, DAP SPX_SKYCOO zero)
  std::string centre_source;
  std::optional<double> spaxel_arcsec;  // from layout cards (PIXSIZE, SPAXSIZE)
  std::optional<double> pa_disk_deg;    // twmock's PA card
  std::optional<double> incl_deg;       // twmock's INCL card
  std::optional<double> distance_mpc;   // twmock's DISTMPC
  std::optional<double> redshift;       // DAP: SCINPVEL / c
  std::string redshift_source;
  std::string frame;  // how the file's velocities are referenced
  int n_masked = 0;
  std::vector<std::string> notes;
};

// Layout readers; each throws InputError naming the file and what is missing.
LayoutRead read_manga_dap(const std::filesystem::path& path, const SurveyReadOptions& options);
LayoutRead read_gist(const std::filesystem::path& path, const SurveyReadOptions& options);
LayoutRead read_phangs(const std::filesystem::path& path, const SurveyReadOptions& options);
LayoutRead read_twmock(const std::filesystem::path& path, const SurveyReadOptions& options);
LayoutRead read_user(const std::filesystem::path& path, const SurveyReadOptions& options);

// Resolves centre, PA, inclination, spaxel, distance and Vsys (survey_geometry.cpp).
SurveyMaps resolve_geometry(LayoutRead&& read, const SurveyReadOptions& options);

// "--layout manga-dap" when the user gave the layout, "layout manga-dap (told
// from the file's content)" when it was detected: messages name what was typed.
std::string layout_label(const SurveyReadOptions& options, MapLayout layout);

// Helpers over an open file.
std::string hdu_label(int number);                             // "#3"
std::string header_text(const FitsHandle& f, int hdu_number);  // 80-character cards
std::optional<CelestialWcs> read_celestial_wcs(const FitsHandle& f, int hdu_number, const std::string& label);
bool has_hdu(const FitsHandle& f, const std::string& extname,
             int type);  // type: IMAGE_HDU, BINARY_TBL, ANY_HDU
int hdu_number(const FitsHandle& f, const std::string& extname, int type);  // 0 if absent
std::string list_hdus(const FitsHandle& f);
std::optional<std::string> primary_string(const FitsHandle& f, const char* key);
std::optional<double> primary_number(const FitsHandle& f, const char* key);
int count_masked(const MapSet& m);
// Plane `plane` (0-based) of image `extname`, which must be nx x ny (x planes);
// InputError naming the file and HDU otherwise.
std::vector<double> read_image_plane(const FitsHandle& f, const std::string& extname, int plane, long nx,
                                     long ny);

// Columns of a binary table, checked against the file before allocating.
struct TableColumns {
  long long n_rows = 0;
  std::vector<std::string> names;
};
TableColumns table_columns(const FitsHandle& f, int hdu_number, const std::string& label);
// One scalar numeric column as doubles; nullopt if the table has no such column.
std::optional<std::vector<double>> read_column(const FitsHandle& f, int hdu_number, const std::string& label,
                                               const std::string& column);

}  // namespace twcore::detail
