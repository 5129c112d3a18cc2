// libFuzzer entry point of one target: compiled once per fuzz binary with
// STEWART_FUZZ_TARGET naming a function of fuzz_targets.hpp (tests/CMakeLists.txt).

#include <cstddef>
#include <cstdint>

#include "tests/fuzz/fuzz_targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  stewart::fuzz::STEWART_FUZZ_TARGET({data, size});
  return 0;
}
