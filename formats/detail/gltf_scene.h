// The door scene (wall, door on its hinge, knob) added to a tinygltf model: kine's own export
// and the character writer (retarget --with-scene) share it. Internal to formats (tinygltf
// never appears in a public header).
#pragma once

#include "kine/motion_clip.h"
#include "kine/scene.h"

namespace tinygltf {
class Model;
struct Animation;
}  // namespace tinygltf

namespace kine::formats::detail {

// Adds the scene objects as box meshes with their materials under new root nodes of the
// model's default scene (placed in its world as they are in kine's: metres, +Y up), and the
// hinges' swing from the clip's hinge tracks as channels of `anim` (with their own key times,
// one per frame from 0). Data at the end of buffer 0 (a GLB's BIN chunk).
void addDoorScene(tinygltf::Model& m, const Scene& scene, const MotionClip& clip, tinygltf::Animation& anim);

}  // namespace kine::formats::detail
