// A libFuzzer target: built once per entry with PG_FUZZ_ENTRY naming it (fuzz/CMakeLists.txt).
#include <cstddef>
#include <cstdint>

#include "entries.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  pg::fuzz::PG_FUZZ_ENTRY(data, size);
  return 0;
}
