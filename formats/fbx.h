// FBX output through Assimp's exporter (Debian's libassimp, 5.2.5 on bookworm): binary FBX 7.5,
// the only kind Blender's importer reads. The skeleton becomes a hierarchy of LimbNodes (every
// joint a bone of one rigidly skinned body mesh made from the body boxes, so importers build
// an armature), the motion one animation stack with a key per frame on every joint's
// translation and rotation (Assimp writes Euler XYZ curves in degrees).
//
// Conventions of the file: +Y up, +Z front (Assimp's fixed GlobalSettings, our own axes) and
// centimetres (UnitScaleFactor 1, which Assimp writes and Maya, Mixamo and Blender read as cm):
// kine's metres are multiplied by 100. Key times are the clip's in seconds; the file's
// TimeMode is set to the clip's rate when FBX has one (120, 100, 60, 50, 48, 30, 25, 24, 96, 72
// fps), otherwise a custom rate, so Blender's scene gets the clip's frames.
//
// What Assimp 5.2.5 gets wrong, and is done here instead (docs/convert.md has the numbers):
// - its binary writer leaves out the 25-byte null record that ends every nested node list
//   (assimp#4686, fixed upstream after 5.2.5 by assimp#4824), so neither Blender nor Assimp
//   itself can read the file: the node records are re-framed with them (a file that has them
//   already, from a fixed Assimp, keeps them);
// - it writes the clock's time in the header: the time stamp is set to 1970-01-01;
// - it writes key times as if ticks were seconds: the animation is given in seconds;
// - it drops the scene root's transform and name: the joints hang under an unnamed root.
#pragma once

#include <string>

#include "kine/motion_clip.h"
#include "kine/skeleton.h"

namespace kine::formats {

// The FBX bytes for `skeleton` and `clip` (the clip must belong to the skeleton). Joints with a
// body box get its 8 corners in the body mesh (kine/rig/clip_edit.h's withBoneBoxes gives a rig
// without boxes a thin one along each bone). Throws std::runtime_error when Assimp fails.
std::string fbxBytes(const Skeleton& skeleton, const MotionClip& clip);

// Writes fbxBytes to `path` atomically (formats/atomic_file.h).
void writeFbx(const Skeleton& skeleton, const MotionClip& clip, const std::string& path);

// The null-record fix above, on its own: `bytes` re-framed so that every node list ends with one
// null record (a file that has them keeps them, once), and the creation time stamp set to
// 1970-01-01 00:00:00 (Assimp writes the clock's: the same motion must give the same bytes).
// Returned unchanged when it is not a binary FBX 7.5; throws std::runtime_error for a node
// record that runs past its parent or the file.
std::string repairAssimpFbx(const std::string& bytes);

}  // namespace kine::formats
