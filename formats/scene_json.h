// A door scene file users hand to `kine learn` and the batch (docs/scene-file.md), read
// through formats/json_input.h, so that errors name the file, line and column, the field,
// what was expected and what was found, on one line; and the versioned JSON of a scene, which
// action.json holds.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "formats/input_error.h"
#include "kine/scene.h"
#include "learn/door_scene.h"

namespace kine::formats {

// A scene file: {"format": "kine-scene", "version": 1, "door": {the fields of
// learn::DoorSceneOptions, "hinge": "left" or "right"}, "obstacles": [{"name", "box": [width,
// height, depth] or "mesh": "chair.obj", "position": [x, y, z], "rotation_degrees": [x, y, z],
// "scale": s}]}, in metres, in the frame the character starts in (at the origin, facing +Z).
// A mesh (OBJ, OFF, PLY, STL; its path relative to the scene file) becomes one fitted box per
// connected part, several for a concave part (an OBB tree's leaves). The flat form of earlier
// versions ({"wall_distance": 0.5, ...}) still reads. Every field is optional (the defaults of
// learn::DoorSceneOptions); unknown fields, numbers a float cannot hold, whole numbers past an int
// and values outside the ranges of learn::makeDoorScene() are InputErrors.
inline constexpr int kSceneFormatVersion = 1;

struct SceneMeshReport {
  std::string name, file;
  int triangles = 0;
  struct Part {
    int triangles = 0;
    int boxes = 0;             // 1, or the leaves of its OBB tree
    double hull_volume = 0.0;  // m^3
    double box_volume = 0.0;   // of its boxes together
    double tightness = 0.0;    // box_volume / hull_volume: 1 is a perfect fit
    double one_box_tightness = 0.0;  // the same for the one tight box around the part
  };
  std::vector<Part> parts;
};
struct SceneFile {
  learn::DoorSceneOptions options;
  int version = 0;  // 0: the flat form
  // The file gives the door's wall_distance; otherwise the start follows the body that learns
  // (learn::followBody).
  bool wall_distance_given = false;
  std::vector<SceneMeshReport> meshes;
};
SceneFile readSceneFile(const std::string& path);
learn::DoorSceneOptions readSceneJson(const std::string& path);  // readSceneFile(path).options
// The versioned form of `options`, obstacles as boxes (a mesh's fitted boxes by value); reads
// back to the same options.
nlohmann::ordered_json sceneToJson(const learn::DoorSceneOptions& options);

}  // namespace kine::formats
