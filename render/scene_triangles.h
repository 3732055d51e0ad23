// The model's things as triangles and marks for a picture (render/filmstrip.h): boxes, a
// posed skeleton's body boxes, a rig's bones, a scene's objects, the goal's outline and the
// door's swing, and a glTF's meshes as formats/gltf_pose.h poses them. What is framed with
// the body and what is scenery is decided here, as are the colours of kine's pictures.
#pragma once

#include <span>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "formats/gltf_pose.h"
#include "kine/fk.h"
#include "kine/motion_clip.h"
#include "kine/obb.h"
#include "kine/scene.h"
#include "kine/skeleton.h"
#include "render/filmstrip.h"
#include "render/raster.h"

namespace kine::render {

// The 12 triangles of a box (centre, unit axes as columns, half extents), outward faces
// counter-clockwise.
void appendBoxTriangles(const glm::vec3& centre, const glm::vec3 axes[3], const glm::vec3& half_extents, const glm::vec3& colour, Role role,
                        std::vector<Triangle>& out, int object = -1);
void appendObbTriangles(const Obb& box, const glm::vec3& colour, Role role, std::vector<Triangle>& out, int object = -1);

// The body boxes of a posed skeleton, those of `hand` and every joint under it (when hand >= 0)
// in the hand's colour.
void appendBodyTriangles(const Skeleton& skeleton, const Pose& pose, int hand, std::vector<Triangle>& out);

// A box along each bone of a rig without body boxes: from the joint to each child, as thick
// as a fifth of its length (within 1.5% and 6% of `rig_size`, the rig's height). `bone[j]`:
// the link from j's parent to j is a bone (not a joint that moves on its own, as Bandai's
// hips under a still root).
void appendBoneTriangles(const Skeleton& skeleton, const Pose& pose, float rig_size, const std::vector<bool>& bone, std::vector<Triangle>& out);

// Which of a scene's objects the camera frames with the body: a door task's door and knob,
// and the user's obstacles (the objects after them) near the character's way (within `reach`
// of the floor area the clip's root crosses). The rest (the wall, far obstacles) is scenery:
// drawn, not fitted.
std::vector<bool> framedObjects(const Scene& scene, const MotionClip& clip, bool door_task, float reach);

// Every object of `scene` as boxes at the given hinge angles and mover offsets, coloured by
// what it is (wall, door, knob, obstacle, a carried object as the knob), each its own object id.
void appendSceneTriangles(const Scene& scene, std::span<const float> hinge_angles, std::span<const glm::vec3> mover_offsets,
                          const std::vector<bool>& framed, std::vector<Triangle>& out);

// The goal region's outline on the floor, labelled "goal".
Mark goalOutline(const Obb& goal);
// The door's swing on the floor: an arc from the closed door's free edge to where it is at
// `angle` (radians) about its hinge.
Mark doorSwing(const Scene& scene, int door, float angle, const std::string& label);

// A glTF's posed triangles (in the file's unit, `unit` metres each) as triangles in metres,
// one object per node. kine's door scene, when the file is one of its exports: the wall is
// scenery, the door and knob targets; everything else is the body. `floor` is lowered to the
// lowest point.
void appendMeshTriangles(const formats::GltfScenePose& meshes, const std::vector<formats::PosedTriangle>& posed, float unit,
                         std::vector<Triangle>& out, float& floor);

}  // namespace kine::render
