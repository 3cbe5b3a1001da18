#pragma once
// Test helpers for the FITS tests: a minimal raw CFITSIO writer (to make
// files twmock did not write, e.g. a MaNGA-DAP-like product or broken
// layouts) and a fully populated MapSet with awkward values.
#include <fitsio.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "twcore/maps.hpp"

namespace twmock_test {

class RawFits {
 public:
  explicit RawFits(const std::filesystem::path& path) {
    std::filesystem::remove(path);
    fits_create_diskfile(&f_, path.c_str(), &status_);
    check("create");
    fits_create_img(f_, BYTE_IMG, 0, nullptr, &status_);
    check("primary");
  }
  ~RawFits() {
    int s = 0;
    if (f_ != nullptr) fits_close_file(f_, &s);
  }
  RawFits(const RawFits&) = delete;
  RawFits& operator=(const RawFits&) = delete;

  // Appends an image HDU of doubles (nz = 1: 2-D) named `extname`.
  void image(const std::string& extname, long nx, long ny, long nz, const std::vector<double>& data,
             int bitpix = DOUBLE_IMG) {
    long naxes[3] = {nx, ny, nz};
    fits_create_img(f_, bitpix, nz > 1 ? 3 : 2, naxes, &status_);
    check("create_img");
    key_str("EXTNAME", extname);
    fits_write_img(f_, TDOUBLE, 1, static_cast<LONGLONG>(data.size()), const_cast<double*>(data.data()),
                   &status_);
    check("write_img " + extname);
  }
  // Appends an image HDU without data (NAXIS = 0), e.g. a header carrying a WCS.
  void empty_image(const std::string& extname = "") {
    fits_create_img(f_, BYTE_IMG, 0, nullptr, &status_);
    check("create empty image");
    if (!extname.empty()) key_str("EXTNAME", extname);
  }
  // Appends a binary table of scalar columns (TFORM "J", "D", "E", ...), all
  // given as doubles (CFITSIO converts to the column's type).
  void table(const std::string& extname, const std::vector<std::string>& names,
             const std::vector<std::string>& forms, const std::vector<std::vector<double>>& columns) {
    std::vector<char*> ttype, tform;
    std::vector<std::string> n = names, fm = forms;
    for (auto& x : n) ttype.push_back(x.data());
    for (auto& x : fm) tform.push_back(x.data());
    const LONGLONG rows = columns.empty() ? 0 : static_cast<LONGLONG>(columns[0].size());
    fits_create_tbl(f_, BINARY_TBL, rows, static_cast<int>(n.size()), ttype.data(), tform.data(), nullptr,
                    extname.c_str(), &status_);
    check("create_tbl " + extname);
    for (std::size_t c = 0; c < columns.size(); ++c) {
      fits_write_col(f_, TDOUBLE, static_cast<int>(c + 1), 1, 1, rows, const_cast<double*>(columns[c].data()),
                     &status_);
      check("write_col " + names[c]);
    }
  }
  void key_lng(const char* key, long long value) {
    fits_write_key_lng(f_, key, static_cast<LONGLONG>(value), nullptr, &status_);
    check(key);
  }
  // Moves to the primary HDU (to add its cards after the extensions exist).
  void to_primary() {
    fits_movabs_hdu(f_, 1, nullptr, &status_);
    check("primary");
  }
  void key_dbl(const char* key, double value) {
    fits_write_key_dbl(f_, key, value, -17, nullptr, &status_);
    check(key);
  }
  void key_str(const char* key, const std::string& value) {
    fits_write_key_str(f_, key, value.c_str(), nullptr, &status_);
    check(key);
  }
  void close() {
    fits_close_file(f_, &status_);
    f_ = nullptr;
    check("close");
  }

 private:
  void check(const std::string& what) {
    if (status_ != 0)
      throw std::runtime_error("test RawFits: " + what + ": status " + std::to_string(status_));
  }
  fitsfile* f_ = nullptr;
  int status_ = 0;
};

// A map set with every optional plane, a cube, bin ids, a mask and full
// provenance; values include -0.0, subnormals and extremes so that a round
// trip through decimal or float32 would show.
inline twcore::MapSet make_full_mapset(int nx = 13, int ny = 9) {
  twcore::MapSet m;
  m.geometry.spaxel_arcsec = 0.4;
  m.geometry.distance_mpc = 100.0;
  m.geometry.centre_x_pix = 6.0;
  m.geometry.centre_y_pix = 4.5;
  m.geometry.pa_disk_deg = 0.1 + 0.2;  // not a short decimal: 0.30000000000000004
  m.geometry.incl_deg = 37.123456789012345;
  m.flux = twcore::Image(nx, ny);
  m.velocity = twcore::Image(nx, ny);
  m.dispersion = twcore::Image(nx, ny);
  m.flux_err = twcore::Image(nx, ny);
  m.velocity_err = twcore::Image(nx, ny);
  m.bin_id = std::vector<int>(static_cast<std::size_t>(nx) * ny);
  m.mask.assign(static_cast<std::size_t>(nx) * ny, 1);
  for (int iy = 0; iy < ny; ++iy) {
    for (int ix = 0; ix < nx; ++ix) {
      const std::size_t k = m.flux.index(ix, iy);
      m.flux(ix, iy) = std::exp(0.37 * ix - 0.21 * iy) / 3.0;
      m.velocity(ix, iy) = 200.0 * std::tanh((ix - 6.0) / 2.7) + 1.0e-3 * iy;
      (*m.dispersion)(ix, iy) = 80.0 + std::sqrt(1.0 + ix * iy);
      (*m.flux_err)(ix, iy) = 0.1 * m.flux(ix, iy) + 1.0e-310;  // subnormal offset
      (*m.velocity_err)(ix, iy) = 1.0 / (1.0 + ix + iy);
      (*m.bin_id)[k] = (ix + 2 * iy) % 7 == 0 ? -1 : (ix / 3) + 5 * (iy / 3);
      if ((ix * 7 + iy * 3) % 11 == 0) m.mask[k] = 0;
    }
  }
  m.velocity(0, 0) = -0.0;
  m.flux(1, 0) = std::numeric_limits<double>::max();
  m.flux(2, 0) = std::numeric_limits<double>::denorm_min();
  m.n_bins = 23;
  twcore::LosvdCube cube;
  cube.nx = nx;
  cube.ny = ny;
  cube.nchan = 5;
  cube.v_min_kms = -25.0;
  cube.channel_kms = 10.0;
  cube.data.resize(static_cast<std::size_t>(nx) * ny * cube.nchan);
  for (std::size_t k = 0; k < cube.data.size(); ++k)
    cube.data[k] = std::sin(0.1 * static_cast<double>(k)) + 1.0;
  m.losvd = cube;
  m.flux_unit = "1e10 Lsun/spaxel";
  m.provenance.phi_bar_deg = 45.0;
  m.provenance.incl_deg = 37.5;
  m.provenance.pa_disk_deg = 90.0;
  m.provenance.dpa_deg = -5.0;
  m.provenance.seeing_fwhm_arcsec = 1.5;
  m.provenance.omega_true_kms_kpc = 41.234567890123;
  m.provenance.n_particles = 123456789012LL;
  return m;
}

}  // namespace twmock_test
