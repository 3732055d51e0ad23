// libFuzzer target: the glTF reader (formats::readGltf). An input that starts with the GLB
// magic "glTF" is read as input.glb, anything else as input.gltf (JSON, buffers best given
// as data: URIs), from a scratch folder of its own. The custom mutator edits the JSON (in a
// GLB: its JSON chunk, or the BIN chunk's bytes) and repacks the container with correct
// lengths, since byte flips rarely get past the GLB header and the JSON syntax.
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "formats/gltf.h"
#include "tools/fuzz/fuzz_input.h"
#include "tools/fuzz/json_mutator.h"

KINE_FUZZ_USE_JSON_MUTATOR()

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const bool binary = size >= 4 && std::memcmp(data, "glTF", 4) == 0;
  const std::string path = kine::fuzz::writeScratchInput(data, size, binary ? ".glb" : ".gltf");
  kine::fuzz::expectCleanRejection([&] { (void)kine::formats::readGltf(path); });
  return 0;
}
