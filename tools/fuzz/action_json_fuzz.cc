// libFuzzer target: action.json (formats::loadAction: the options made into a task, the recorded poses read; version 1 re-simulated).
// The structure-aware JSON mutator (tools/fuzz/json_mutator.h) changes values, not bytes.
#include <cstddef>
#include <cstdint>

#include "formats/action_task.h"
#include "tools/fuzz/fuzz_input.h"
#include "tools/fuzz/json_mutator.h"

KINE_FUZZ_USE_JSON_MUTATOR()

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = kine::fuzz::writeScratchInput(data, size, ".json");
  kine::fuzz::expectCleanRejection([&] { (void)kine::formats::loadAction(path); });
  return 0;
}
