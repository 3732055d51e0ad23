// What touching a scene object means: the contact semantics every caller shares. Each object
// has a role: an obstacle (any overlap with the body is a collision, except by the body boxes
// allowed to touch it, optionally only while a sensor senses), a sensor (a zone, the object's
// box grown by a margin, that notices chosen body boxes and never collides: a knob to reach,
// a grasp zone) or ignored. Rules are data, like a CollisionState: a task keeps one set per
// phase (the knob is a sensor while the door is closed and part of the door once it opens)
// and asks the same two queries, overlap now and overlap swept along a path.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "kine/collision_world.h"
#include "kine/fk.h"

namespace kine {

// kGrasp: a thing to take hold of (a cup): a sensor of the `sensing` body boxes (the gripping
// hand) within its margin, with a sensor bit like a sensor's, and at once an obstacle to the
// body, except the `bodies`, which may touch it while it senses.
enum class ContactRole : std::uint8_t { kObstacle, kSensor, kIgnored, kGrasp };

struct ObjectRule {
  ContactRole role = ContactRole::kObstacle;
  // obstacle, grasp: body boxes (by index, one flag per body box; empty: none) that may touch
  // it without a collision; sensor: the body boxes it senses (empty: all).
  std::vector<unsigned char> bodies;
  std::vector<unsigned char> sensing;  // grasp: the body boxes it senses (empty: all)
  int only_while_sensing = -1;  // obstacle: the allowance holds only while this sensor object senses
  float margin = 0.0f;          // sensor, grasp: its zone is the object's box grown by this on every side
};

struct ContactRules {
  std::vector<ObjectRule> objects;  // one per scene object
  bool body_body = false;           // body pairs (CollisionWorld::bodyPairs) collide too
};

// Every object an obstacle, nothing allowed: what "any collision" means.
ContactRules obstacleRules(const CollisionWorld& world);
// Checks the rules fit the world (one rule per object, flags per body box, sensors named by
// only_while_sensing are sensors or grasps, at most 64 sensors, finite margins of at least 0); throws
// std::invalid_argument saying which.
void validate(const CollisionWorld& world, const ContactRules& rules);

struct ContactReport {
  bool collision = false;
  Contact first;             // the first collision, in findCollisions' order (objects, then body pairs)
  std::uint64_t sensed = 0;  // bit k: the k-th sensor or grasp object (in object order) senses a body box
};
// Which sensor bit an object has, or -1 when it is neither a sensor nor a grasp.
int sensorBit(const ContactRules& rules, int object);

// The contacts of the boxes in `state` (world boxes up to date) under `rules`. Does not
// allocate; rules must have passed validate() for this world.
ContactReport queryContacts(const CollisionWorld& world, const CollisionState& state, const ContactRules& rules);

// The same query swept along a straight move of the root: at `samples - 1` evenly spaced
// points strictly between the pose's root position and root + `move` (the ends are the
// caller's states), the body boxes are placed by FK and queried. Returns at the first
// collision; `sensed` gathers every sample's sensors. `pose` is left at the last sample
// placed; state.body likewise. Does not allocate.
ContactReport sweptContacts(const CollisionWorld& world, const Skeleton& skeleton, Pose& pose, CollisionState& state,
                            const ContactRules& rules, const glm::vec3& move, int samples);

}  // namespace kine
