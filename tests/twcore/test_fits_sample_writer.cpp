// fits_sample_writer <out.fits> [RA DEC]: writes the full sample map set of
// the FITS tests (every optional plane, a cube, bins, a mask), with a
// celestial WCS when RA and Dec (deg) are given, for the astropy check
// (scripts/check_fits_astropy.py) registered in tests/twcore/fits.cmake.
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>

#include "test_fits_raw.hpp"
#include "twcore/fits_io.hpp"

int main(int argc, char* argv[]) {
  if (argc != 2 && argc != 4) {
    std::fprintf(stderr, "usage: fits_sample_writer <out.fits> [RA DEC]\n");
    return 2;
  }
  try {
    // 21 x 15 spaxels, centre (10, 7) 0-based: CRPIX (11, 8).
    twcore::MapSet m = twmock_test::make_full_mapset(21, 15);
    m.geometry.centre_x_pix = 10.0;
    m.geometry.centre_y_pix = 7.0;
    const std::filesystem::path out(argv[1]);
    if (out.has_parent_path()) std::filesystem::create_directories(out.parent_path());
    twcore::FitsWriteOptions o;
    if (argc == 4)
      o.centre_sky = twcore::SkyCoord{std::strtod(argv[2], nullptr), std::strtod(argv[3], nullptr)};
    twcore::write_maps(m, out, o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fits_sample_writer: %s\n", e.what());
    return 1;
  }
  return 0;
}
