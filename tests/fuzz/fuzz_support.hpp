#pragma once
// Shared by the libFuzzer targets (docs/RELIABILITY.md, scripts/fuzz.sh):
// the input as a file (the readers take paths), and a reader of fuzz bytes
// for the targets that build their input from them.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

namespace fuzz {

// Writes the input to a per-process file (in /dev/shm when there is one)
// named `name` and returns its path.
std::filesystem::path input_file(const std::uint8_t* data, std::size_t size, const std::string& name);

// Takes values from the fuzz bytes, front to back; zeros once they run out.
class Bytes {
 public:
  Bytes(const std::uint8_t* data, std::size_t size) : p_(data), n_(size) {}
  std::uint8_t byte() { return n_ ? (--n_, *p_++) : 0; }
  bool flag() { return byte() & 1; }
  std::uint32_t u32() {
    std::uint32_t v = 0;
    for (int k = 0; k < 4; ++k) v = (v << 8) | byte();
    return v;
  }
  // 0 <= value < n (n > 0)
  std::uint32_t below(std::uint32_t n) { return u32() % n; }
  // A double: ordinary values most of the time, the awkward ones often.
  double number();
  std::size_t left() const { return n_; }

 private:
  const std::uint8_t* p_;
  std::size_t n_;
};

}  // namespace fuzz

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);
