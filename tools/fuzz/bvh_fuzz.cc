// libFuzzer target: the BVH reader (formats::parseBvh) and, for a file it accepts, the
// conversion to a skeleton and clip (formats::toAnimation). Byte-level mutation with the
// keyword dictionary tools/fuzz/bvh.dict.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "formats/bvh.h"
#include "tools/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  kine::fuzz::expectCleanRejection([&] {
    (void)kine::formats::toAnimation(kine::formats::parseBvh(text, "fuzz.bvh"));
  });
  return 0;
}
