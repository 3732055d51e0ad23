// libFuzzer target: a scene file for kine learn --scene (formats::readSceneJson).
// The structure-aware JSON mutator (tools/fuzz/json_mutator.h) changes values, not bytes.
#include <cstddef>
#include <cstdint>

#include "formats/scene_json.h"
#include "tools/fuzz/fuzz_input.h"
#include "tools/fuzz/json_mutator.h"

KINE_FUZZ_USE_JSON_MUTATOR()

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = kine::fuzz::writeScratchInput(data, size, ".json");
  kine::fuzz::expectCleanRejection([&] { (void)kine::formats::readSceneJson(path); });
  return 0;
}
