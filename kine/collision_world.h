// Collision between the character's body boxes and the scene (and, optionally, between body
// boxes). CollisionWorld is the model: which boxes ride on which bones, the scene objects and
// the body pairs worth testing. CollisionState is the data of one evaluation: world boxes,
// hinge angles, which objects are enabled, and the contacts found. Queries never allocate.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "kine/fk.h"
#include "kine/obb.h"
#include "kine/scene.h"
#include "kine/skeleton.h"

namespace kine {

struct BodyBox {
  int joint = -1;  // the bone that carries the box
  Obb local;       // in that joint's frame
};

struct BodyPair {
  int a = -1;  // body box indices, a < b
  int b = -1;
};

class CollisionWorld {
 public:
  // Body boxes come from the skeleton's per-joint boxes. Body pairs skip (1) parent and
  // child, (2) siblings (bones hinged on the same parent, whose boxes meet near it in
  // ordinary poses: the thighs against the lower spine, the clavicles against the neck) and
  // (3) boxes that already overlap at the rest pose: always-touching neighbours.
  CollisionWorld(const Skeleton& skeleton, Scene scene);

  std::span<const BodyBox> bodyBoxes() const { return body_boxes_; }
  std::span<const BodyPair> bodyPairs() const { return body_pairs_; }
  const Scene& scene() const { return scene_; }
  // Index of the body box carried by `joint`, or -1.
  int bodyBoxOf(int joint) const { return box_of_joint_[joint]; }
  const std::string& bodyName(int box) const { return body_names_[box]; }

 private:
  std::vector<BodyBox> body_boxes_;
  std::vector<std::string> body_names_;
  std::vector<int> box_of_joint_;
  std::vector<BodyPair> body_pairs_;
  Scene scene_;
};

enum class ContactKind { kBodyScene, kBodyBody };

struct Contact {
  ContactKind kind = ContactKind::kBodyScene;
  int body = -1;   // body box index
  int other = -1;  // scene object index (kBodyScene) or second body box (kBodyBody)
};

struct CollisionState {
  CollisionState() = default;
  explicit CollisionState(const CollisionWorld& world);

  std::vector<Obb> body;                 // world boxes, from updateBodyBoxes
  std::vector<Obb> scene;                // world boxes, from updateSceneBoxes
  std::vector<float> hinge_angles;       // one per scene hinge, radians
  std::vector<glm::vec3> mover_offsets;  // one per scene mover, metres
  std::vector<unsigned char> scene_enabled;  // 1: the object collides; 0: ignored
  bool body_body = true;                 // test body pairs too
  std::vector<Contact> contacts;         // from findCollisions; capacity for every pair
};

// World boxes of the body from a pose whose world transforms are up to date.
void updateBodyBoxes(const CollisionWorld& world, const Pose& pose, CollisionState& state);
// World boxes of the scene objects from state.hinge_angles and state.mover_offsets.
void updateSceneBoxes(const CollisionWorld& world, CollisionState& state);

// True at the first overlapping pair (body-scene pairs first, then body pairs).
bool anyCollision(const CollisionWorld& world, const CollisionState& state);
// Fills state.contacts with every overlapping pair, in a fixed order, and returns the count.
int findCollisions(const CollisionWorld& world, CollisionState& state);
// "Bip01 R Hand / door" or "Bip01 L Calf / Bip01 R Calf".
std::string describe(const CollisionWorld& world, const Contact& contact);

}  // namespace kine
