// The obstacles of a scene file, read from a JSON list: shared by the scene file's reader and
// action.json's, which holds a copy of its scene (meshes there already fitted into boxes).
#pragma once

#include <string>

#include "formats/json_input.h"
#include "formats/scene_json.h"
#include "learn/door_scene.h"

namespace kine::formats::detail {

// Appends each obstacle to out.options.obstacles (and a mesh's report to out.meshes).
// `folder` ends with '/' or is empty: where mesh paths are resolved; `meshes` false refuses
// them. Each obstacle's node is added to `options` under "door scene obstacle 'NAME'".
void readObstacles(const JsonNode& list, const std::string& folder, bool meshes, SceneFile& out, OptionFields& options);
// A goal region {"box", "position", "rotation_degrees"}.
Obb readGoal(const JsonNode& node, OptionFields& options);
// Walls with doorways (or solid), appended to scene.walls:
// [{"name", "distance", "thickness", "width", "height", "doorway": {"width", "height", "offset"} or false}].
void readWalls(const JsonNode& list, learn::DoorSceneOptions& scene, OptionFields& options);
// Where the character starts in the room, {"position": [x, y, z], "heading_degrees": h}, into
// the options' start_position and start_heading_degrees.
void readStart(const JsonNode& node, learn::DoorSceneOptions& scene, OptionFields& options);

}  // namespace kine::formats::detail
