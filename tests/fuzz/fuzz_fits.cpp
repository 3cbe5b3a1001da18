// libFuzzer target: the FITS map reader on raw bytes, with twmock's own
// extension names and with 3-D planes and inverse variances. Expected
// rejections are twcore::Error; anything else is a finding.
#include "fuzz_support.hpp"
#include "twcore/error.hpp"
#include "twcore/fits_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = fuzz::input_file(data, size, "maps.fits");
  try {
    (void)twcore::read_maps(path);
  } catch (const twcore::Error&) {
  }
  try {
    twcore::FitsReadOptions o;
    o.errors_are_ivar = true;
    o.velocity_plane = 1;
    o.flux_err_ext = "FLUX";
    o.mask_ext = "VEL";
    (void)twcore::read_maps(path, o);
  } catch (const twcore::Error&) {
  }
  return 0;
}
