#include "fuzz_support.hpp"

#include <unistd.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>

namespace fuzz {

std::filesystem::path input_file(const std::uint8_t* data, std::size_t size, const std::string& name) {
  static const std::filesystem::path dir = [] {
    std::error_code ec;
    const std::filesystem::path base =
        std::filesystem::is_directory("/dev/shm", ec) ? "/dev/shm" : std::filesystem::temp_directory_path();
    const std::filesystem::path d = base / ("twmock-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  const std::filesystem::path path = dir / name;
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

double Bytes::number() {
  static const double special[] = {0.0,
                                   -0.0,
                                   1.0,
                                   -1.0,
                                   0.5,
                                   2.0,
                                   1.0e-300,
                                   1.0e300,
                                   std::numeric_limits<double>::quiet_NaN(),
                                   std::numeric_limits<double>::infinity(),
                                   -std::numeric_limits<double>::infinity(),
                                   std::numeric_limits<double>::denorm_min(),
                                   2147483648.0,
                                   4294967296.0,
                                   9.3e18,
                                   3.0856775814913673e21,
                                   1.988409870698051e43};
  const std::uint8_t k = byte();
  if (k < 96) return special[k % (sizeof special / sizeof special[0])];
  if (k < 160) return static_cast<double>(static_cast<std::int32_t>(u32()));
  std::uint64_t bits = (static_cast<std::uint64_t>(u32()) << 32) | u32();
  double d = 0.0;
  std::memcpy(&d, &bits, sizeof d);
  return d;
}

}  // namespace fuzz
