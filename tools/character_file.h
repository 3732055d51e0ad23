// The character a learning job runs on, read from a file: a Biped JSON, or any rig (BVH,
// glTF) measured by joint role into a Biped of its proportions. Shared by `kine learn` and
// `kine batch`.
#pragma once

#include <string>
#include <vector>

#include "kine/biped.h"
#include "tools/rig_file.h"

namespace kine::cli {

// A rig whose height is not a human one (the 0.2 m authored-scale soldier, the 3 m robot) is
// scaled to `height`, and a note says so. Notes (that one, a BVH's guessed units) are printed
// on stderr as "PATH: note", or appended to `notes` when it is given.
// Throws formats::InputError for a malformed file and std::invalid_argument for another
// extension or a bad option.
BipedOptions loadCharacter(const std::string& path, const RigOptions& rigOptions, float height,
                           std::vector<std::string>* notes = nullptr);

}  // namespace kine::cli
