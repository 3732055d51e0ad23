// The door task's scenes: the paper's wall with a doorway, a door panel on a hinge and a knob,
// with the walls, obstacles, goal and start a scene file adds. Built in the character's frame
// (the character at the origin facing +Z) as a kine::Scene the collision world takes.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "kine/obb.h"
#include "kine/scene.h"

namespace kine::learn {

// The paper's scene. The character stands at the origin facing +Z; the wall's near face is
// the plane z = wall_distance. The door panel sits in the doorway flush with the wall's far
// face and hinges on its far edge, so positive angles swing it away from the character (+Z);
// with swing_toward, it sits flush with the near face, hinges on its near edge, and positive
// angles swing it toward the character (-Z).
// The knob is on the character's side of the panel, its centre knob_height above the floor
// and knob_inset from the panel's free edge. Objects: "wall left", "wall right", "lintel",
// "door", "knob"; hinge: "door hinge" (0 closed, up to max_open_degrees).
// A fixed obstacle the user adds to the scene (a table, a box fitted to a chair's mesh), in
// the world: the frame the character starts in (at the origin, facing +Z).
struct SceneBox {
  std::string name;
  Obb box;
};

// A wall across the character's way beyond (or before) the door's, with a doorway that has
// no door, or none (a solid wall): rooms behind rooms. Metres, in the character's frame.
struct SceneWall {
  std::string name;             // its boxes: "NAME left", "NAME right", "NAME lintel"; or "NAME" when solid
  float distance = 2.0f;        // from the start to the wall's near face, 0.05-30
  float thickness = 0.15f;      // 0.02-2
  float width = 4.0f;           // 0.5-50, centred on the character's way
  float height = 2.5f;          // 0.5-20
  bool doorway = true;          // false: a solid wall
  float doorway_width = 1.0f;   // 0.3-5, inside the wall
  float doorway_height = 2.1f;  // 0.5-20, below the wall's height
  float doorway_offset = 0.0f;  // the doorway's centre to the character's left (+X) of its way
};

struct DoorSceneOptions {
  float wall_distance = 0.44f;  // the start is within reach of the knob for a 1.75 m Biped
  float wall_thickness = 0.15f;
  float wall_width = 4.0f;
  float wall_height = 2.5f;
  float door_width = 0.90f;
  float door_height = 2.00f;
  float door_thickness = 0.04f;
  float door_clearance = 0.01f;   // gap between the panel and the frame on each side and at the floor
  float knob_height = 1.0f;
  float knob_inset = 0.07f;       // knob centre to the panel's free edge
  float knob_size = 0.06f;        // the knob is a cube of this side standing out of the panel
  bool hinge_on_left = true;      // on the character's left (+X), so the knob is on its right
  float max_open_degrees = 100.0f;
  // false: the door swings away from the character (pushed open); true: toward it (pulled
  // open): the panel sits flush with the wall's near face and hinges on its near edge.
  bool swing_toward = false;
  std::vector<SceneWall> walls;     // added after the door's objects, in order, then the obstacles
  std::vector<SceneBox> obstacles;  // added after the door's objects and the walls, in order
  // Where the door task ends: the character's root on the floor inside this box, beyond the
  // wall; none: just through the doorway (the body past the wall's far face).
  std::optional<Obb> goal;
  // Where the character starts in the room and which way it faces: obstacles and the goal are
  // then in the room's frame, and the door stands across the character's way, wall_distance
  // ahead of the start. The heading turns the character about +Y from facing +Z (90: facing
  // +X). Default: the room's frame is the character's.
  glm::vec3 start_position{0.0f};
  float start_heading_degrees = 0.0f;
};

Placement startPlacement(const DoorSceneOptions& options);
// The options in the character's frame: obstacles and goal moved out of the room's frame, the
// start at the origin. The same options when there is no start.
DoorSceneOptions inCharacterFrame(const DoorSceneOptions& options);
// Throws std::invalid_argument naming the option when a size is outside its range (metres:
// wall_distance 0.05-10, wall_thickness 0.02-2, wall_width 0.5-50, wall_height 0.5-20,
// door_width 0.3-5, door_height 0.5-5, door_thickness 0.005-0.5 and at most the wall's,
// door_clearance 0-0.1, knob_size 0.01-0.3), the knob is off the panel, the door does not fit
// the wall, or max_open_degrees is outside (0, 180]; a start position that is not finite or
// beyond 1000 m, a heading outside [-360, 360]; a wall out of its ranges (SceneWall), whose
// doorway does not fit it, or that overlaps the door's wall; or an obstacle without a name, with a
// name another object has, with a centre or sizes that are not finite, half extents outside
// (0, 100] metres or axes that are not orthonormal (at most 100,000 obstacles).
// The scene is built in the character's frame (inCharacterFrame).
Scene makeDoorScene(const DoorSceneOptions& options = {});

}  // namespace kine::learn
