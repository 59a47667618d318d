// One libFuzzer program: DECKLAND_FUZZ_BODY names the function of fuzz_targets.h it runs.
#include <cstddef>
#include <cstdint>

#include "fuzz_targets.h"
#ifdef DECKLAND_FUZZ_ROS
#include "ros_fuzz_targets.h"
#endif

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  deckland::fuzz::DECKLAND_FUZZ_BODY(data, size);
  return 0;
}
