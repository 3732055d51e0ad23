// `kine batch merge DIR -o LIBRARY`: the finished jobs of a batch gathered into a library for
// `kine crowd`: a copy of each done job's action.json and an index, LIBRARY/library.json
// (character, action, variant, file, solution length, hashes; docs/batch.md). The library
// stands alone: the batch can be rerun, moved or deleted after.
#pragma once

#include <string>

namespace kine::cli {

inline constexpr const char* kLibraryIndexName = "library.json";

// Returns the exit status: 0 every job merged, 1 some were not done (failed or pending: listed
// on stderr and in the index's "left_out"; the others are merged). Throws formats::InputError
// for a bad DIR or a batch with no job done (nothing written), formats::OutputError when the
// library cannot be written (nothing of it left half-written).
int mergeBatch(const std::string& dir, const std::string& library);

}  // namespace kine::cli
