// Small CFITSIO helpers of the survey readers: headers as text, the celestial
// WCS of an HDU, HDU look-ups, and scalar columns of binary tables read with
// their claimed size checked against the file.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <string>
#include <system_error>
#include <vector>

#include "fits/fits_cards.hpp"
#include "fits/survey_internal.hpp"
#include "twcore/error.hpp"

namespace twcore::detail {

namespace {

void move_to(const FitsHandle& f, int number) {
  int status = 0;
  fits_movabs_hdu(f.get(), number, nullptr, &status);
  f.check(status, "moving to HDU " + std::to_string(number));
}

}  // namespace

// Built by appending: GCC 12 warns falsely (-Wrestrict) on "#" + std::string&&.
std::string hdu_label(int number) {
  std::string s(1, '#');
  s += std::to_string(number);
  return s;
}

std::string header_text(const FitsHandle& f, int number) {
  move_to(f, number);
  char* text = nullptr;
  int nkeys = 0;
  int status = 0;
  fits_hdr2str(f.get(), 1, nullptr, 0, &text, &nkeys, &status);
  std::string out = text != nullptr ? std::string(text) : std::string();
  if (text != nullptr) fits_free_memory(text, &status);
  f.check(status, "HDU " + std::to_string(number) + ": reading the header");
  return out;
}

std::optional<CelestialWcs> read_celestial_wcs(const FitsHandle& f, int number, const std::string& label) {
  return CelestialWcs::from_header(header_text(f, number), f.name() + ": HDU " + label);
}

int hdu_number(const FitsHandle& f, const std::string& extname, int type) {
  int status = 0;
  fits_movnam_hdu(f.get(), type, const_cast<char*>(extname.c_str()), 0, &status);
  if (status != 0) {
    fits_clear_errmsg();
    return 0;
  }
  int number = 0;
  fits_get_hdu_num(f.get(), &number);
  return number;
}

bool has_hdu(const FitsHandle& f, const std::string& extname, int type) {
  return hdu_number(f, extname, type) > 0;
}

std::string list_hdus(const FitsHandle& f) {
  int status = 0;
  int n = 0;
  fits_get_num_hdus(f.get(), &n, &status);
  if (status != 0) return "(unknown)";
  std::string out;
  for (int k = 2; k <= n; ++k) {
    move_to(f, k);
    const auto name = read_string(f, card::extname, hdu_label(k));
    int type = IMAGE_HDU;
    fits_get_hdu_type(f.get(), &type, &status);
    if (!out.empty()) out += ", ";
    out += name ? *name : hdu_label(k);
    if (type != IMAGE_HDU) out += " (table)";
  }
  return out.empty() ? "no extensions" : out;
}

std::optional<std::string> primary_string(const FitsHandle& f, const char* key) {
  move_to(f, 1);
  return read_string(f, key, "primary");
}

std::optional<double> primary_number(const FitsHandle& f, const char* key) {
  move_to(f, 1);
  return read_double(f, key, "primary");
}

int count_masked(const MapSet& m) {
  return static_cast<int>(std::count(m.mask.begin(), m.mask.end(), std::uint8_t{0}));
}

std::vector<double> read_image_plane(const FitsHandle& f, const std::string& extname, int plane, long nx,
                                     long ny) {
  const int number = hdu_number(f, extname, IMAGE_HDU);
  if (number == 0)
    throw InputError(f.name() + ": no image extension " + extname + "; the file has: " + list_hdus(f));
  move_to(f, number);
  int status = 0, naxis = 0;
  long naxes[3] = {1, 1, 1};
  fits_get_img_dim(f.get(), &naxis, &status);
  f.check(status, "HDU " + extname + ": reading NAXIS");
  if (naxis != 2 && naxis != 3) {
    throw InputError(f.name() + ": HDU " + extname + " has NAXIS = " + std::to_string(naxis) +
                     ": expected a 2-D image or a 3-D stack");
  }
  fits_get_img_size(f.get(), naxis, naxes, &status);
  f.check(status, "HDU " + extname + ": reading NAXISn");
  if (naxes[0] != nx || naxes[1] != ny || plane < 0 || plane >= naxes[2]) {
    throw InputError(f.name() + ": HDU " + extname + " is " + std::to_string(naxes[0]) + "x" +
                     std::to_string(naxes[1]) + "x" + std::to_string(naxes[2]) + ": expected " +
                     std::to_string(nx) + "x" + std::to_string(ny) + " with a plane " +
                     std::to_string(plane));
  }
  std::vector<double> v(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny));
  long first[3] = {1, 1, plane + 1};
  int any_null = 0;
  fits_read_pix(f.get(), TDOUBLE, first, static_cast<LONGLONG>(v.size()), nullptr, v.data(), &any_null,
                &status);
  f.check(status, "HDU " + extname + ": reading plane " + std::to_string(plane));
  return v;
}

TableColumns table_columns(const FitsHandle& f, int number, const std::string& label) {
  move_to(f, number);
  TableColumns t;
  int status = 0;
  LONGLONG rows = 0;
  int ncols = 0;
  fits_get_num_rowsll(f.get(), &rows, &status);
  fits_get_num_cols(f.get(), &ncols, &status);
  f.check(status, "table " + label + ": reading NAXIS2 / TFIELDS");
  const auto row_bytes = read_long(f, "NAXIS1", label).value_or(0);
  // The rows a table claims must fit in the file (a damaged or hostile NAXIS2
  // would otherwise size the allocations below). A compressed file's size
  // says nothing of its inflated content: there the cap is 2e7 rows, more
  // spaxels than any IFS map (a 4500 x 4500 mosaic).
  std::error_code ec;
  const auto size = std::filesystem::file_size(f.name(), ec);
  const bool compressed = f.name().size() > 3 && f.name().compare(f.name().size() - 3, 3, ".gz") == 0;
  const double claimed = static_cast<double>(rows) * static_cast<double>(std::max<long long>(row_bytes, 1));
  if (rows < 0 || (!ec && !compressed && claimed > static_cast<double>(size)) || rows > 20000000LL) {
    throw InputError(f.name() + ": table " + label + " claims " + std::to_string(rows) + " rows of " +
                     std::to_string(row_bytes) + " bytes, more than the file holds: the file is damaged");
  }
  t.n_rows = rows;
  for (int c = 1; c <= ncols; ++c) {
    char key[FLEN_KEYWORD];
    std::snprintf(key, sizeof(key), "TTYPE%d", c);
    t.names.push_back(read_string(f, key, label).value_or(""));
  }
  return t;
}

std::optional<std::vector<double>> read_column(const FitsHandle& f, int number, const std::string& label,
                                               const std::string& column) {
  const TableColumns t = table_columns(f, number, label);
  int status = 0;
  int colnum = 0;
  fits_get_colnum(f.get(), CASEINSEN, const_cast<char*>(column.c_str()), &colnum, &status);
  if (status != 0) {
    fits_clear_errmsg();
    return std::nullopt;
  }
  int typecode = 0;
  LONGLONG repeat = 0, width = 0;
  fits_get_eqcoltypell(f.get(), colnum, &typecode, &repeat, &width, &status);
  f.check(status, "table " + label + ": column " + column);
  if (repeat != 1 || typecode == TSTRING || typecode == TLOGICAL) {
    throw InputError(f.name() + ": table " + label + ": column " + column + " has " + std::to_string(repeat) +
                     " elements of type code " + std::to_string(typecode) + " per row: expected one number");
  }
  std::vector<double> v(static_cast<std::size_t>(t.n_rows));
  if (t.n_rows == 0) return v;
  int any_null = 0;
  // Null values (TNULL) become NaN and are masked by the readers.
  double nan = std::numeric_limits<double>::quiet_NaN();
  fits_read_col(f.get(), TDOUBLE, colnum, 1, 1, t.n_rows, &nan, v.data(), &any_null, &status);
  f.check(status, "table " + label + ": reading column " + column);
  return v;
}

}  // namespace twcore::detail
