#include "learn/door_scene.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <unordered_set>
#include <utility>

#include <glm/geometric.hpp>

namespace kine::learn {

namespace {
Obb boxFromBounds(glm::vec3 lo, glm::vec3 hi) {
  Obb b;
  b.center = 0.5f * (lo + hi);
  b.half_extents = 0.5f * (hi - lo);
  return b;
}
std::string number(float v) {
  std::ostringstream s;
  s << v;  // 1e-30 stays 1e-30 (std::to_string would print 0.000000)
  return s.str();
}
// Sizes of a room and a door a person walks through: small enough to stay in the task's reach,
// large enough that a box stays a box (a 1e-30 m wall cannot be hit by a swept step).
void inRange(const char* option, float value, float lo, float hi) {
  if (!(value >= lo && value <= hi)) {
    throw std::invalid_argument(std::string("door scene ") + option + ": expected " + number(lo) + " to " + number(hi) +
                                " metres, got " + number(value));
  }
}

// The sizes, the doorway in the wall, the knob on the panel and the swing, checked in this order.
void validateDoorSizes(const DoorSceneOptions& o) {
  inRange("wall_distance", o.wall_distance, 0.05f, 10.0f);
  inRange("wall_thickness", o.wall_thickness, 0.02f, 2.0f);
  inRange("wall_width", o.wall_width, 0.5f, 50.0f);
  inRange("wall_height", o.wall_height, 0.5f, 20.0f);
  inRange("door_width", o.door_width, 0.3f, 5.0f);
  inRange("door_height", o.door_height, 0.5f, 5.0f);
  inRange("door_thickness", o.door_thickness, 0.005f, 0.5f);
  inRange("door_clearance", o.door_clearance, 0.0f, 0.1f);
  inRange("knob_size", o.knob_size, 0.01f, 0.3f);
  if (!(o.door_thickness <= o.wall_thickness)) {
    throw std::invalid_argument("door scene door_thickness: expected at most the wall thickness " + number(o.wall_thickness) +
                                " metres, got " + number(o.door_thickness));
  }
  const float openingWidth = o.door_width + 2.0f * o.door_clearance;
  const float openingHeight = o.door_height + o.door_clearance;
  if (!(openingWidth < o.wall_width) || !(openingHeight < o.wall_height)) {
    throw std::invalid_argument("door scene: expected the doorway (" + std::to_string(openingWidth) + " x " +
                                std::to_string(openingHeight) + " m) to fit inside the wall");
  }
  if (!(o.knob_inset - 0.5f * o.knob_size >= 0.0f && o.knob_inset + 0.5f * o.knob_size <= o.door_width)) {
    throw std::invalid_argument("door scene knob_inset: expected the knob on the panel, got " + number(o.knob_inset));
  }
  if (!(o.knob_height - 0.5f * o.knob_size >= 0.0f && o.knob_height + 0.5f * o.knob_size <= o.door_height)) {
    throw std::invalid_argument("door scene knob_height: expected the knob on the panel, got " + number(o.knob_height));
  }
  if (!(o.max_open_degrees > 0.0f && o.max_open_degrees <= 180.0f)) {
    throw std::invalid_argument("door scene max_open_degrees: expected (0, 180], got " + number(o.max_open_degrees));
  }
}

void validateStart(const DoorSceneOptions& o) {
  if (!(std::isfinite(o.start_position.x) && std::isfinite(o.start_position.y) && std::isfinite(o.start_position.z)) ||
      std::fabs(o.start_position.x) > 1000.0f || std::fabs(o.start_position.y) > 1000.0f || std::fabs(o.start_position.z) > 1000.0f) {
    throw std::invalid_argument("door scene start: expected a position of finite coordinates within 1000 metres");
  }
  if (!(o.start_heading_degrees >= -360.0f && o.start_heading_degrees <= 360.0f)) {
    throw std::invalid_argument("door scene start: expected heading_degrees from -360 to 360, got " + number(o.start_heading_degrees));
  }
  if (o.obstacles.size() > 100000) throw std::invalid_argument("door scene obstacles: expected at most 100000, got " + std::to_string(o.obstacles.size()));
}

// The door's wall (left, right, lintel), the panel on its hinge and the knob on the panel.
void addDoorAndWall(const DoorSceneOptions& o, Scene& s) {
  const float openingWidth = o.door_width + 2.0f * o.door_clearance;
  const float openingHeight = o.door_height + o.door_clearance;
  const float zNear = o.wall_distance, zFar = o.wall_distance + o.wall_thickness;
  const float halfOpening = 0.5f * openingWidth, halfWall = 0.5f * o.wall_width;
  s.objects.push_back({"wall left", boxFromBounds({halfOpening, 0, zNear}, {halfWall, o.wall_height, zFar}), -1});
  s.objects.push_back({"wall right", boxFromBounds({-halfWall, 0, zNear}, {-halfOpening, o.wall_height, zFar}), -1});
  s.objects.push_back({"lintel", boxFromBounds({-halfOpening, openingHeight, zNear}, {halfOpening, o.wall_height, zFar}), -1});

  // Closed panel: x in [-w/2, w/2], flush with the far face. The hinge edge is at +X when the
  // hinge is on the character's left; the free edge (and the knob) at the other side.
  const float hingeSign = o.hinge_on_left ? 1.0f : -1.0f;
  const float halfDoor = 0.5f * o.door_width;
  SceneHinge hinge;
  hinge.name = "door hinge";
  // A door pulled open (swing_toward) sits flush with the near face instead.
  const float panelFar = o.swing_toward ? zNear + o.door_thickness : zFar;
  hinge.pivot = glm::vec3(hingeSign * halfDoor, 0.0f, o.swing_toward ? zNear : zFar);
  // Turning about +Y moves a point at -X (relative to the pivot) toward +Z: opening away;
  // about -Y, toward the character.
  hinge.axis = glm::vec3(0.0f, o.swing_toward ? -hingeSign : hingeSign, 0.0f);
  hinge.min_radians = 0.0f;
  hinge.max_radians = o.max_open_degrees * 3.14159265358979323846f / 180.0f;
  s.hinges.push_back(hinge);
  const float panelBottom = o.door_clearance;
  s.objects.push_back({"door", boxFromBounds({-halfDoor, panelBottom, panelFar - o.door_thickness},
                                             {halfDoor, panelBottom + o.door_height, panelFar}), 0});
  const float knobX = -hingeSign * (halfDoor - o.knob_inset);
  const float knobFace = panelFar - o.door_thickness;
  const float k = 0.5f * o.knob_size;
  s.objects.push_back({"knob", boxFromBounds({knobX - k, o.knob_height - k, knobFace - o.knob_size},
                                             {knobX + k, o.knob_height + k, knobFace}), 0});
}

// A wall across the way: three boxes around its doorway, or one when solid; clear of the
// door's wall (z from zNear to zFar), its boxes' names new.
void addWall(const SceneWall& w, float zNear, float zFar, std::unordered_set<std::string>& names, Scene& s) {
  const std::string what = "door scene wall '" + w.name + "'";
  if (w.name.empty()) throw std::invalid_argument("door scene walls: expected a name for each, got an empty one");
  auto range = [&](const char* key, float v, float lo, float hi) {
    if (!(v >= lo && v <= hi)) throw std::invalid_argument(what + " " + key + ": expected " + number(lo) + " to " + number(hi) + " metres, got " + number(v));
  };
  range("distance", w.distance, 0.05f, 30.0f);
  range("thickness", w.thickness, 0.02f, 2.0f);
  range("width", w.width, 0.5f, 50.0f);
  range("height", w.height, 0.5f, 20.0f);
  const float near = w.distance, far = w.distance + w.thickness;
  if (near < zFar && far > zNear) {
    throw std::invalid_argument(what + ": expected it clear of the door's wall (z " + number(zNear) + " to " + number(zFar) + "), found it from z " +
                                number(near) + " to " + number(far));
  }
  const float half = 0.5f * w.width;
  std::vector<std::pair<std::string, Obb>> boxes;
  if (!w.doorway) {
    boxes.push_back({w.name, boxFromBounds({-half, 0, near}, {half, w.height, far})});
  } else {
    range("doorway_width", w.doorway_width, 0.3f, 5.0f);
    range("doorway_height", w.doorway_height, 0.5f, 20.0f);
    range("doorway_offset", w.doorway_offset, -25.0f, 25.0f);
    const float lo = w.doorway_offset - 0.5f * w.doorway_width, hi = w.doorway_offset + 0.5f * w.doorway_width;
    if (!(lo > -half && hi < half && w.doorway_height < w.height)) {
      throw std::invalid_argument(what + ": expected the doorway (" + number(w.doorway_width) + " x " + number(w.doorway_height) + " m, " +
                                  number(w.doorway_offset) + " m to the left) inside the wall (" + number(w.width) + " x " + number(w.height) + " m)");
    }
    boxes.push_back({w.name + " left", boxFromBounds({hi, 0, near}, {half, w.height, far})});
    boxes.push_back({w.name + " right", boxFromBounds({-half, 0, near}, {lo, w.height, far})});
    boxes.push_back({w.name + " lintel", boxFromBounds({lo, w.doorway_height, near}, {hi, w.height, far})});
  }
  for (auto& [name, box] : boxes) {
    if (!names.insert(name).second) throw std::invalid_argument(what + ": expected names no other object has, found a second '" + name + "'");
    s.objects.push_back({name, box, -1});
  }
}

// A fixed obstacle, given in the room's frame and placed into the character's by `place`.
void addObstacle(const SceneBox& b, const Placement& place, std::unordered_set<std::string>& names, Scene& s) {
  const std::string what = "door scene obstacle '" + b.name + "'";
  if (b.name.empty()) throw std::invalid_argument("door scene obstacles: expected a name for each, got an empty one");
  if (!names.insert(b.name).second) throw std::invalid_argument(what + ": expected a name no other object has");
  const Obb& x = b.box;
  bool finite = std::isfinite(x.center.x) && std::isfinite(x.center.y) && std::isfinite(x.center.z);
  for (int i = 0; i < 3; ++i) {
    finite = finite && std::isfinite(x.half_extents[i]) && std::isfinite(x.axes[i].x) && std::isfinite(x.axes[i].y) && std::isfinite(x.axes[i].z);
  }
  if (!finite) throw std::invalid_argument(what + ": expected a finite centre, axes and size");
  for (int i = 0; i < 3; ++i) {
    if (!(x.half_extents[i] > 0.0f && x.half_extents[i] <= 100.0f)) {
      throw std::invalid_argument(what + ": expected half extents in (0, 100] metres, got " + number(x.half_extents[i]));
    }
    for (int k = 0; k < 3; ++k) {
      if (std::fabs(glm::dot(x.axes[i], x.axes[k]) - (i == k ? 1.0f : 0.0f)) > 1e-3f) {
        throw std::invalid_argument(what + ": expected orthonormal axes");
      }
    }
  }
  s.objects.push_back({b.name, place.box(x), -1});
}
}  // namespace

Scene makeDoorScene(const DoorSceneOptions& o) {
  validateDoorSizes(o);
  Scene s;
  addDoorAndWall(o, s);
  validateStart(o);
  std::unordered_set<std::string> names;
  for (const SceneObject& obj : s.objects) names.insert(obj.name);
  if (o.walls.size() > 64) throw std::invalid_argument("door scene walls: expected at most 64, got " + std::to_string(o.walls.size()));
  const float zNear = o.wall_distance, zFar = o.wall_distance + o.wall_thickness;
  for (const SceneWall& w : o.walls) addWall(w, zNear, zFar, names, s);
  const Placement place = startPlacement(o).inverse();  // obstacles: from the room into the character's frame
  for (const SceneBox& b : o.obstacles) addObstacle(b, place, names, s);
  return s;
}

Placement startPlacement(const DoorSceneOptions& o) {
  Placement p;
  p.position = o.start_position;
  // A whole turn is none: 360 and -360 are 0.
  const float heading = std::remainder(o.start_heading_degrees, 360.0f);
  p.heading_radians = heading == 0.0f ? 0.0f : heading * 3.14159265358979323846f / 180.0f;
  return p;
}

DoorSceneOptions inCharacterFrame(const DoorSceneOptions& o) {
  const Placement toCharacter = startPlacement(o).inverse();
  if (toCharacter.identity()) return o;
  DoorSceneOptions c = o;
  for (SceneBox& b : c.obstacles) b.box = toCharacter.box(b.box);
  if (c.goal) c.goal = toCharacter.box(*c.goal);
  c.start_position = glm::vec3(0.0f);
  c.start_heading_degrees = 0.0f;
  return c;
}

}  // namespace kine::learn
