// One libFuzzer harness; GEOGRASP_FUZZ_TARGET names the target in targets.hpp.
#include <cstdio>
#include <cstdlib>

#include "targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    fuzz::GEOGRASP_FUZZ_TARGET(data, size);
  } catch (const fuzz::FuzzFinding& e) {
    std::fprintf(stderr, "FUZZ FINDING: %s\n", e.what());
    std::abort();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "FUZZ FINDING: an exception geograsp does not own: %s\n", e.what());
    std::abort();
  }
  return 0;
}
