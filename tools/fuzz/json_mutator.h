// A structure-aware mutator for JSON inputs (glTF, GLB, action.json, character and scene
// files), for LLVMFuzzerCustomMutator: byte flips mostly break the syntax (or, for a GLB,
// the container's lengths) and never get past the parser, so this parses the document,
// changes a few values the way hostile files do (integers to neighbours, -1, 2^31 and
// beyond; arrays shortened, extended, reordered; indices swapped; values of the wrong
// type), writes the JSON back and, for a GLB, repacks the container with correct lengths.
#pragma once

#include <cstddef>
#include <cstdint>

namespace kine::fuzz {

// libFuzzer's own mutator (LLVMFuzzerMutate), for the byte-level fallback.
using ByteMutator = std::size_t (*)(std::uint8_t* data, std::size_t size, std::size_t max_size);

// Mutates `data` (`size` bytes, room for `max_size`) in place and returns the new size.
// Inputs that do not parse as JSON (or GLB) get `bytes`, and so does one call in eight.
std::size_t mutateJsonOrGlb(std::uint8_t* data, std::size_t size, std::size_t max_size, unsigned seed,
                            ByteMutator bytes);

}  // namespace kine::fuzz

// Makes mutateJsonOrGlb the fuzz binary's custom mutator (libFuzzer looks these two symbols
// up by name; one use per target).
#define KINE_FUZZ_USE_JSON_MUTATOR()                                                                              \
  extern "C" std::size_t LLVMFuzzerMutate(std::uint8_t* data, std::size_t size, std::size_t max_size);          \
  extern "C" std::size_t LLVMFuzzerCustomMutator(std::uint8_t* data, std::size_t size, std::size_t max_size,     \
                                                 unsigned int seed) {                                            \
    return kine::fuzz::mutateJsonOrGlb(data, size, max_size, seed, LLVMFuzzerMutate);                            \
  }
