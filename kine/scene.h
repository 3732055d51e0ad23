// Scene objects the character collides with and touches: boxes fixed in the world or carried
// by a hinge (a door). The Scene is the model; hinge angles are data (CollisionState).
// The door scenes (the paper's and those of scene files) are built by learn/door_scene.h.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

#include "kine/obb.h"

namespace kine {

struct SceneHinge {
  std::string name;
  glm::vec3 pivot{0.0f};             // a point on the hinge line, world, metres
  glm::vec3 axis{0.0f, 1.0f, 0.0f};  // unit direction of the hinge line; positive angles turn about it
  float min_radians = 0.0f;
  float max_radians = 0.0f;
};

// A free mover: what carries an object that the character picks up (a cup in the hand). Its
// value is a world translation from where the object stands, metres.
struct SceneMover {
  std::string name;
};

struct SceneObject {
  std::string name;
  Obb box;         // world box when its hinge (if any) is at angle 0 and its mover (if any) at 0
  int hinge = -1;  // index into Scene::hinges, or -1 for an object fixed in the world
  int mover = -1;  // index into Scene::movers, or -1 (an object has a hinge or a mover, not both)
};

struct Scene {
  std::vector<SceneObject> objects;
  std::vector<SceneHinge> hinges;
  std::vector<SceneMover> movers;

  int findObject(std::string_view name) const;  // -1 if none
  int findHinge(std::string_view name) const;   // -1 if none
};

// The object's world box with the hinges at the given angles (one per hinge, radians) and the
// movers at the given translations (one per mover; empty: all at zero).
Obb worldBox(const Scene& scene, int object, std::span<const float> hinge_angles,
             std::span<const glm::vec3> mover_offsets = {});

// The character's starting frame placed in the room: a turn about +Y by the heading, then the
// start position. identity() when the scene gives no start.
struct Placement {
  glm::vec3 position{0.0f};
  float heading_radians = 0.0f;
  bool identity() const { return heading_radians == 0.0f && position == glm::vec3(0.0f); }
  glm::quat rotation() const;                     // the turn about +Y
  glm::vec3 point(const glm::vec3& p) const;      // character frame -> room
  glm::vec3 direction(const glm::vec3& d) const;  // character frame -> room, no translation
  Obb box(const Obb& b) const;
  Placement inverse() const;                      // room -> character frame
};
// A scene (in the character's frame) moved into the room: every box, hinge pivot and axis.
Scene placed(const Scene& scene, const Placement& placement);

}  // namespace kine
