// MAXScript output for 3ds Max (no Max here: written to the documented API and tested as
// text). Max is Z-up and we write centimetres: Max (x, y, z) = ours (x, -z, y) * 100.
// Biped mode creates the character with biped.createNew (every structure parameter
// explicit) and keys it in freeform at every frame with biped.setTransform, root first;
// plain-node mode creates point helpers named and parented like the skeleton and keys their
// transforms, for skeletons that are not Bipeds. The scene objects become boxes, the door's
// hinge a dummy whose rotation is keyed. Negative numbers are written in parentheses:
// MAXScript reads "f 1.8 -90" as a subtraction.
#pragma once

#include <string>

#include "kine/biped.h"
#include "kine/motion_clip.h"
#include "kine/scene.h"
#include "kine/skeleton.h"

namespace kine::formats {

enum class MaxScriptMode { kBiped, kNodes };

struct MaxScriptOptions {
  MaxScriptMode mode = MaxScriptMode::kBiped;
  BipedOptions biped;  // the structure biped.createNew is given (Biped mode)
  std::string title = "kine action";
};

// Throws std::invalid_argument for an invalid clip or (Biped mode) a skeleton without the
// Biped's joints.
std::string writeMaxScript(const Skeleton& skeleton, const MotionClip& clip, const Scene* scene,
                           const MaxScriptOptions& options = {});

// A joint's bone frame at rest in Max's world: X along the bone toward its first child (up for
// the trunk), Z toward the character's front where that is not along the bone (else up),
// Y = Z x X. Biped bones point their local X along the bone; the twist convention about it is
// ours. Columns are the axes.
glm::dmat3 maxRestBoneFrame(const Skeleton& skeleton, int joint);

}  // namespace kine::formats
