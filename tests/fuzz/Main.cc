// One libFuzzer executable per target: E2ESIM_FUZZ_TARGET names the function.
#include <cstddef>
#include <cstdint>
#include <string>

#include "tests/fuzz/Targets.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  e2e::fuzz::E2ESIM_FUZZ_TARGET(std::string(reinterpret_cast<const char*>(data), size));
  return 0;
}
