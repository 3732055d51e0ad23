// Pure edits of a motion: the changes mocap users make on the way from one file to another
// (resample, trim, units, root motion removed, mirrored, joints renamed by role). Each takes a
// skeleton and its clip and returns a new clip (or a new skeleton and clip); nothing here
// reads or writes files. Invalid arguments throw std::invalid_argument naming the value and
// the range it must lie in. Conventions are the library's: metres, seconds, +Y up.
#pragma once

#include <string>
#include <vector>

#include "kine/motion_clip.h"
#include "kine/rig/roles.h"
#include "kine/skeleton.h"

namespace kine {

// A skeleton and a motion of it, for the edits that change the skeleton too.
struct Motion {
  Skeleton skeleton;
  MotionClip clip;
};

// The editable description of a built skeleton (degrees back in the DOFs), for edits that
// rebuild it.
RawSkeleton describeSkeleton(const Skeleton& skeleton);

// The clip at `fps` frames per second, from time 0 to its duration: rotations by slerp,
// translations and hinge angles linearly. The frame count is round(duration * fps) + 1 and
// the last frame is the source's last pose (so when the duration is not a whole number of
// new frames, the last interval is shorter in the source by under half a frame). A 1-frame
// clip stays one frame. Throws for fps that is not a finite number in (0, 10000].
MotionClip resampleClip(const Skeleton& skeleton, const MotionClip& clip, double fps);

// The part of the clip from `from_s` to `to_s` seconds (both included), starting at time 0,
// at the source's frame time; times between frames are interpolated, and the last frame is
// the pose at `to_s`. Throws when from_s < 0, from_s > to_s, or to_s is past the duration
// (by more than a thousandth of a frame).
MotionClip trimClip(const Skeleton& skeleton, const MotionClip& clip, double from_s, double to_s);

// Every length times `factor` (offsets, translation tracks, body boxes): a change of units.
// Throws for a factor that is not finite and > 0.
Motion scaleMotion(const Skeleton& skeleton, const MotionClip& clip, double factor);

// Root motion removed on the ground plane: the world X and Z of `motion_joint` (the joint
// that carries it, see rootMotionJoint) stay at their first frame's values; its height and
// every rotation are kept. The joint must have a translation track (else the clip is
// returned as it is: nothing moves it).
MotionClip removeRootMotion(const Skeleton& skeleton, const MotionClip& clip, int motion_joint);

// Left and right swapped: each joint's partner is the joint with its role on the other side,
// else (fingers, end sites) the child at the same place under its parent's partner, else the
// joint itself. The mirror plane is the character's sagittal plane at rest: vertical, through
// the hips' (else the root's) rest position, its normal the rest direction from the right to
// the left thigh (else upper arm, else X). Each joint's world motion relative to its rest,
// W(t) * inverse(W_rest), is its partner's reflected (M D M); a joint with a translation track
// goes to its partner's reflected world position. For a rig whose rest is symmetric, every
// world position is its partner's reflected; for any rig, mirroring twice is the identity.
MotionClip mirrorClip(const Skeleton& skeleton, const RoleMap& roles, const MotionClip& clip);

// The joint each joint is mirrored onto (as mirrorClip pairs them).
std::vector<int> mirrorPartners(const Skeleton& skeleton, const RoleMap& roles);

enum class NameProfile {
  kKeep,              // names as they are
  kBiped,             // 3ds Max Biped names: "Bip01 Pelvis", "Bip01 L UpperArm"; a root without a role "Bip01"
  kCharacterStudio,   // Character Studio BVH words: Hips, LeftHip, LeftShoulder, ...
  kMixamo,            // Mixamo's: "mixamorig:Hips", "mixamorig:LeftArm" (kine/rig/rig_names.h)
};
// "keep", "biped", "cs" or "mixamo"; throws std::invalid_argument.
NameProfile parseNameProfile(const std::string& name);

// The skeleton with its joints renamed by role in `profile`; joints without a role (or
// without a word for it) keep their names, made unique with _2, _3. kCharacterStudio needs
// the body roles (requireBodyRoles throws otherwise).
Skeleton renameByRole(const Skeleton& skeleton, const RoleMap& roles, NameProfile profile);

// The motion in a world turned by `turn` (a rotation about the origin): every world position p
// becomes turn * p and every joint's world rotation W becomes turn * W * inverse(turn), so the
// joints' frames turn with the world and a rest rotation of identity stays identity (a BVH's
// zero pose stands along the turned up axis). Offsets, rest rotations, translation tracks,
// rotations, body boxes and DOF axes are re-expressed; hinge tracks are kept (a scene is not
// part of the motion).
Motion turnWorld(const Skeleton& skeleton, const MotionClip& clip, const glm::quat& turn);

// The motion moved rigidly in the world: the root's rotation becomes turn * rotation and its
// translation turn * translation + position at every frame (the root gets a translation track
// if it has none); the mover tracks, world translations, turn with it; hinge tracks are kept.
// The skeleton is unchanged. What places an action learned in the character's frame at the
// scene file's start in the room.
MotionClip placeClip(const Skeleton& skeleton, const MotionClip& clip, const glm::quat& turn, const glm::vec3& position);

// Our +Y-up world as a Z-up one (3ds Max's and Blender's): (x, y, z) -> (x, -z, y), the MAXScript
// writer's and Blender's glTF importer's mapping; a rotation of +90 degrees about +X. +Y up
// becomes +Z up and a character facing +Z faces -Y (Max's and Blender's front view).
glm::quat yUpToZUp();

// The pose at `time_s` (interpolated between frames as trimClip does) made the rest pose, for a
// file whose rest is not a useful one (an A-pose, a zero pose that is no pose, a bind pose far
// from the motion). The new skeleton has every rest rotation identity (the library's convention:
// a BVH's zero pose is the rest) and each joint's offset is its bone at that instant, in world
// axes: the root's offset is its world position then, every other joint's offset is
// world(joint) - world(parent) then. Bone lengths are kept; a joint with a translation track
// takes the length its track has then. The clip is re-expressed so that every world position
// at every frame is unchanged: with W the world rotations and P the world positions at `time_s`,
// each local rotation q becomes W(parent) * q * inverse(W(joint)) (identity at `time_s`) and each
// translation track t becomes W(parent) * t. Body boxes turn with their joints; DOFs are dropped
// (their limits were about the old rest). Throws for a time outside [0, duration] (by more than
// a thousandth of a frame).
Motion restFromTime(const Skeleton& skeleton, const MotionClip& clip, double time_s);

// A new root joint named `name` at the world origin (identity rotation, no box) above the
// skeleton's root, which keeps its motion: Character Studio wants Hips below a root of its own.
Motion addRootAbove(const Skeleton& skeleton, const MotionClip& clip, const std::string& name);

// Every leaf joint whose name does not end in "_End" gets a child "<name>_End" a quarter of
// its own bone further along (a BVH writes leaves as End Sites: this keeps the leaf a named
// joint with its rotation). Rotations of the new joints are identity, their offsets rest.
Motion addEndSites(const Skeleton& skeleton, const MotionClip& clip);

// The skeleton with a thin box along each bone, in the joint's frame from the joint toward
// the mean of its children (width 15% of the bone, at least 0.5% of the rig's size), for
// skeletons without body boxes (a file's rig): the glTF body mesh shows them. A skeleton
// with any box is returned as it is.
Skeleton withBoneBoxes(const Skeleton& skeleton);

}  // namespace kine
