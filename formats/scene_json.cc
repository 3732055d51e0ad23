#include "formats/scene_json.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>

#include "formats/detail/json_fields.h"
#include "formats/detail/scene_json.h"
#include "formats/json_input.h"
#include "formats/mesh_read.h"
#include "kine/mesh/obb_fit.h"
#include "kine/mesh/obb_tree.h"

namespace kine::formats {

using detail::boolean;
using detail::guarded;
using detail::number;
using detail::readObject;
using detail::Setter;
using detail::text;

namespace {

constexpr float kPiF = 3.14159265358979323846f;

// The door's fields, shared by the flat form (at the root) and the versioned one ("door").
std::map<std::string, Setter> doorFields(learn::DoorSceneOptions& o, bool versioned) {
  std::map<std::string, Setter> fields = {
      {"wall_distance", number(o.wall_distance)},
      {"wall_thickness", number(o.wall_thickness)},
      {"wall_width", number(o.wall_width)},
      {"wall_height", number(o.wall_height)},
      {"door_width", number(o.door_width)},
      {"door_height", number(o.door_height)},
      {"door_thickness", number(o.door_thickness)},
      {"door_clearance", number(o.door_clearance)},
      {"knob_height", number(o.knob_height)},
      {"knob_inset", number(o.knob_inset)},
      {"knob_size", number(o.knob_size)},
      {"max_open_degrees", number(o.max_open_degrees)}};
  if (versioned) {
    fields["hinge"] = [&o](const JsonNode& v) {
      const std::string side = v.string();
      if (side != "left" && side != "right") v.fail("\"left\" or \"right\" (the character's side of the hinge)", v.describe());
      o.hinge_on_left = side == "left";
    };
    fields["swing"] = [&o](const JsonNode& v) {
      const std::string way = v.string();
      if (way != "away" && way != "toward") v.fail("\"away\" or \"toward\" (which way the door swings from the character)", v.describe());
      o.swing_toward = way == "toward";
    };
  } else {
    fields["type"] = [](const JsonNode& v) {
      if (v.string() != "door") v.fail("\"door\"", v.describe());
    };
    fields["hinge_on_left"] = boolean(o.hinge_on_left);
  }
  return fields;
}

glm::vec3 vec3(const JsonNode& v, const std::string& what, double lo, double hi, const std::string& unit) {
  v.expectArray(what, 3);
  return {v[0].real(lo, hi, unit), v[1].real(lo, hi, unit), v[2].real(lo, hi, unit)};
}

// X, then Y, then Z, about the world axes.
glm::mat3 rotationXyz(const glm::vec3& degrees) {
  const glm::quat q = glm::angleAxis(degrees.z * kPiF / 180.0f, glm::vec3(0, 0, 1)) * glm::angleAxis(degrees.y * kPiF / 180.0f, glm::vec3(0, 1, 0)) *
                      glm::angleAxis(degrees.x * kPiF / 180.0f, glm::vec3(1, 0, 0));
  return glm::mat3_cast(q);
}

// The boxes that stand for one connected part of a mesh: its tight box when that is within
// 1.5 times its convex hull's volume; otherwise (a concave part: an L, a chair) the boxes of
// its OBB tree at the shallowest depth whose boxes together are within 1.5 times the hull's
// volume, or its leaves, at most 64 boxes.
std::vector<Obb> fitCollisionBoxes(const TriangleMesh& part) {
  constexpr double kLoose = 1.5;
  const Obb one = fitTightObb(part.vertices);
  const double hull = convexHullVolume(part.vertices);
  if (part.triangles.size() < 2 || hull <= 0 || volume(one) <= kLoose * hull) return {one};
  ObbTreeOptions options;
  options.fit = ObbFitOptions{8, 4};  // a scene is fitted once per read: faster fits per node
  const ObbTree tree(part, options);
  std::vector<Obb> best{one};
  for (int depth = 1; depth <= tree.depth() && depth <= 6; ++depth) {
    std::vector<Obb> boxes = boxesAtDepth(tree, depth);
    if (boxes.size() > 64) break;
    double total = 0;
    for (const Obb& b : boxes) total += volume(b);
    best = std::move(boxes);
    if (total <= kLoose * hull) break;
  }
  return best;
}

}  // namespace

Obb detail::readGoal(const JsonNode& node, OptionFields& options) {
  node.expectObject("a goal region: {\"box\": [w, h, d], \"position\": [x, y, z], \"rotation_degrees\"}");
  glm::vec3 position(0.0f), rotation(0.0f), size(0.0f);
  const std::map<std::string, Setter> fields = {
      {"box", [&](const JsonNode& v) { size = vec3(v, "[width, height, depth] in metres", 1e-2, 200, "metres"); }},
      {"position", [&](const JsonNode& v) { position = vec3(v, "[x, y, z] in metres", -1000, 1000, "metres"); }},
      {"rotation_degrees", [&](const JsonNode& v) { rotation = vec3(v, "[x, y, z] in degrees", -360, 360, "degrees"); }}};
  readObject(node, "a goal region", fields, options);
  if (!node.has("box")) node.failPlain("a goal region with a \"box\"", "none");
  options.add("door scene goal", node);
  return Obb{position, rotationXyz(rotation), 0.5f * size};
}

void detail::readWalls(const JsonNode& list, learn::DoorSceneOptions& scene, OptionFields& options) {
  list.expectArray("a list of walls");
  options.add("door scene walls", list);  // "door scene walls: expected at most 64"
  for (std::size_t i = 0; i < list.size(); ++i) {
    const JsonNode node = list[i];
    node.expectObject("a wall: {\"name\", \"distance\", \"thickness\", \"width\", \"height\", \"doorway\"}");
    learn::SceneWall w;
    std::optional<JsonNode> doorway;
    const std::map<std::string, Setter> fields = {{"name", text(w.name)},           {"distance", number(w.distance)},
                                                  {"thickness", number(w.thickness)}, {"width", number(w.width)},
                                                  {"height", number(w.height)},       {"doorway", [&](const JsonNode& v) { doorway = v; }}};
    readObject(node, "a wall", fields, options);
    if (!node.has("name")) node.failPlain("a wall with a \"name\"", "none");
    if (w.name.empty() || w.name.find(':') != std::string::npos) node["name"].fail("a name for the wall, without ':'", node["name"].describe());
    if (!doorway) node.failPlain("a wall with a \"doorway\" ({\"width\", \"height\", \"offset\"}, or false for a solid wall)", "none");
    const std::string option = "door scene wall '" + w.name + "'";
    for (const char* key : {"distance", "thickness", "width", "height"}) {
      if (const std::optional<JsonNode> v = node.find(key)) options.add(option + " " + key, *v);
    }
    if (doorway->json().is_boolean() && !doorway->boolean()) {
      w.doorway = false;
    } else {
      if (!doorway->json().is_object()) doorway->fail("a doorway {\"width\", \"height\", \"offset\"}, or false for a solid wall", doorway->describe());
      const std::map<std::string, Setter> door = {
          {"width", number(w.doorway_width)}, {"height", number(w.doorway_height)}, {"offset", number(w.doorway_offset)}};
      readObject(*doorway, "a doorway", door, options);
      for (const char* key : {"width", "height", "offset"}) {
        if (const std::optional<JsonNode> v = doorway->find(key)) options.add(option + " doorway_" + key, *v);
      }
    }
    options.add(option, node);
    scene.walls.push_back(w);
  }
}

void detail::readStart(const JsonNode& node, learn::DoorSceneOptions& scene, OptionFields& options) {
  node.expectObject("the start: {\"position\": [x, y, z], \"heading_degrees\": h}");
  const std::map<std::string, Setter> fields = {
      {"position", [&](const JsonNode& v) { scene.start_position = vec3(v, "[x, y, z] in metres", -1000, 1000, "metres"); }},
      {"heading_degrees", [&](const JsonNode& v) { scene.start_heading_degrees = v.real(-360, 360, "degrees"); }}};
  readObject(node, "the start", fields, options);
  options.add("door scene start", node);
}

namespace {

void readObstacle(const JsonNode& node, const std::string& folder, bool meshes, SceneFile& out, OptionFields& options) {
  node.expectObject("an obstacle: {\"name\", \"box\": [w, h, d] or \"mesh\": FILE, \"position\", \"rotation_degrees\", \"scale\"}");
  std::string name;
  std::optional<JsonNode> box, mesh;
  glm::vec3 position(0.0f), rotation(0.0f);
  float scale = 1.0f;
  const std::map<std::string, Setter> fields = {
      {"name", text(name)},
      {"box", [&](const JsonNode& v) { box = v; }},
      {"mesh", [&](const JsonNode& v) { mesh = v; }},
      {"position", [&](const JsonNode& v) { position = vec3(v, "[x, y, z] in metres", -1000, 1000, "metres"); }},
      {"rotation_degrees", [&](const JsonNode& v) { rotation = vec3(v, "[x, y, z] in degrees", -360, 360, "degrees"); }},
      {"scale", [&](const JsonNode& v) { scale = v.real(1e-4, 1e4, ""); }}};
  readObject(node, "an obstacle", fields, options);
  if (!node.has("name")) node.failPlain("an obstacle with a \"name\"", "none");
  if (name.empty()) node["name"].fail("a name for the obstacle", "an empty one");
  if (box.has_value() == mesh.has_value()) node.failPlain("an obstacle with either \"box\" or \"mesh\"", box ? "both" : "neither");
  const glm::mat3 r = rotationXyz(rotation);
  const std::string option = "door scene obstacle '" + name + "'";
  options.add(option, node);
  if (box) {
    const glm::vec3 size = vec3(*box, "[width, height, depth] in metres", 1e-4, 200, "metres") * scale;
    out.options.obstacles.push_back({name, Obb{position, r, 0.5f * size}});
    return;
  }
  if (!meshes) mesh->fail("a box (a file's own copy of a scene holds its meshes as boxes)", mesh->describe());
  const std::string file = mesh->string();
  if (file.empty()) mesh->fail("a mesh file (OBJ, OFF, PLY or STL)", mesh->describe());
  const std::string path = !file.empty() && file[0] == '/' ? file : folder + file;
  TriangleMesh m;
  try {
    m = readMesh(path);
  } catch (const InputError& e) {
    throw InputError(mesh->where() + ": " + e.what());
  }
  // Placed in the room: every vertex within 1000 m of the character, as positions are.
  for (std::size_t i = 0; i < m.vertices.size(); ++i) {
    glm::vec3& v = m.vertices[i];
    v = position + r * (v * scale);
    if (!(std::fabs(v.x) <= 1000.0f && std::fabs(v.y) <= 1000.0f && std::fabs(v.z) <= 1000.0f)) {
      mesh->failPlain("a mesh whose vertices, scaled, turned and placed, lie within 1000 m of the character (" + file + ")",
                      "vertex " + std::to_string(i + 1) + " at (" + std::to_string(v.x) + ", " + std::to_string(v.y) + ", " + std::to_string(v.z) + ")");
    }
  }
  SceneMeshReport report;
  report.name = name;
  report.file = file;
  report.triangles = static_cast<int>(m.triangles.size());
  std::vector<TriangleMesh> parts;
  try {
    parts = connectedParts(m);
  } catch (const std::invalid_argument& e) {
    throw InputError(mesh->where() + ": " + path + ": " + e.what());
  }
  for (std::size_t p = 0; p < parts.size(); ++p) {
    std::vector<Obb> boxes;
    try {
      boxes = fitCollisionBoxes(parts[p]);
    } catch (const std::invalid_argument& e) {
      throw InputError(mesh->where() + ": " + path + ": " + e.what());
    }
    SceneMeshReport::Part part;
    part.triangles = static_cast<int>(parts[p].triangles.size());
    part.boxes = static_cast<int>(boxes.size());
    part.hull_volume = convexHullVolume(parts[p].vertices);
    for (std::size_t b = 0; b < boxes.size(); ++b) {
      part.box_volume += 8.0 * boxes[b].half_extents.x * boxes[b].half_extents.y * boxes[b].half_extents.z;
      const std::string boxName = name + (parts.size() > 1 ? " part " + std::to_string(p + 1) : "") + (boxes.size() > 1 ? " box " + std::to_string(b + 1) : "");
      Obb fitted = boxes[b];
      for (int i = 0; i < 3; ++i) fitted.half_extents[i] = std::max(fitted.half_extents[i], 1e-4f);  // a flat part still collides
      out.options.obstacles.push_back({boxName, fitted});
      options.add("door scene obstacle '" + boxName + "'", node);
    }
    part.tightness = part.hull_volume > 0 ? part.box_volume / part.hull_volume : 0.0;
    part.one_box_tightness = part.hull_volume > 0 ? volume(fitTightObb(parts[p].vertices)) / part.hull_volume : 0.0;
    report.parts.push_back(part);
  }
  out.meshes.push_back(std::move(report));
}

}  // namespace

void detail::readObstacles(const JsonNode& list, const std::string& folder, bool meshes, SceneFile& out, OptionFields& options) {
  list.expectArray("a list of obstacles");
  for (std::size_t i = 0; i < list.size(); ++i) readObstacle(list[i], folder, meshes, out, options);
}

SceneFile readSceneFile(const std::string& path) {
  return guarded(path, [&] {
    const JsonDocument document(path);
    OptionFields options(document);
    SceneFile out;
    learn::DoorSceneOptions& o = out.options;
    const JsonNode root = document.root();
    root.expectObject("a JSON object describing a door scene");
    if (!root.has("format")) {
      readObject(root, "a door scene", doorFields(o, false), options, "door scene ");
      options.add("door scene", root);  // "door scene: expected the doorway to fit inside the wall"
    } else {
      const std::size_t slash = path.find_last_of('/');
      const std::string folder = slash == std::string::npos ? std::string() : path.substr(0, slash + 1);
      const std::map<std::string, Setter> fields = {
          {"format", [](const JsonNode& v) {
             if (v.string() != "kine-scene") v.fail("\"kine-scene\"", v.describe());
           }},
          {"version", [&](const JsonNode& v) { out.version = static_cast<int>(v.integer(1, kSceneFormatVersion)); }},
          {"door", [&](const JsonNode& v) {
             readObject(v, "the door and its wall", doorFields(o, true), options, "door scene ");
             options.add("door scene", v);  // "door scene: expected the doorway to fit inside the wall"
           }},
          {"obstacles", [&](const JsonNode& v) { detail::readObstacles(v, folder, true, out, options); }},
          {"goal", [&](const JsonNode& v) { o.goal = detail::readGoal(v, options); }},
          {"start", [&](const JsonNode& v) { detail::readStart(v, o, options); }},
          {"walls", [&](const JsonNode& v) { detail::readWalls(v, o, options); }}};
      if (!root.has("door")) options.add("door scene", root);
      readObject(root, "a kine scene", fields, options);
      if (!root.has("version")) root.failPlain("a \"version\" (1)", "none");
    }
    out.wall_distance_given = root.has("format") ? root.has("door") && root["door"].has("wall_distance") : root.has("wall_distance");
    try {
      learn::makeDoorScene(o);
    } catch (const std::invalid_argument& e) {
      options.rethrow(e);
    }
    return out;
  });
}

learn::DoorSceneOptions readSceneJson(const std::string& path) { return readSceneFile(path).options; }

nlohmann::ordered_json sceneToJson(const learn::DoorSceneOptions& o) {
  auto r6 = [](double v) { return std::round(v * 1e6) / 1e6 + 0.0; };  // + 0.0: no "-0.0"
  nlohmann::ordered_json j;
  j["format"] = "kine-scene";
  j["version"] = kSceneFormatVersion;
  j["door"] = {{"wall_distance", r6(o.wall_distance)},   {"wall_thickness", r6(o.wall_thickness)}, {"wall_width", r6(o.wall_width)},
               {"wall_height", r6(o.wall_height)},       {"door_width", r6(o.door_width)},         {"door_height", r6(o.door_height)},
               {"door_thickness", r6(o.door_thickness)}, {"door_clearance", r6(o.door_clearance)}, {"knob_height", r6(o.knob_height)},
               {"knob_inset", r6(o.knob_inset)},         {"knob_size", r6(o.knob_size)},           {"hinge", o.hinge_on_left ? "left" : "right"},
               {"max_open_degrees", r6(o.max_open_degrees)}};
  if (o.swing_toward) j["door"]["swing"] = "toward";
  // The box's axes as X, Y, Z rotations (R = Rz Ry Rx), in double: Y from the first column,
  // Z from it too (any Z at the gimbal, where Y is +-90 degrees), then X from what is left
  // once Y and Z are undone, so that the three always compose back to R.
  auto boxJson = [&](const Obb& box) {
    const glm::dmat3 a(box.axes);
    const double cy = std::hypot(a[0][0], a[0][1]);
    const double ryd = std::atan2(-a[0][2], cy);
    const double rzd = cy > 1e-6 ? std::atan2(a[0][1], a[0][0]) : 0.0;
    const glm::dmat3 undo = glm::transpose(glm::dmat3(glm::rotate(glm::dmat4(1.0), rzd, glm::dvec3(0, 0, 1)) *
                                                      glm::rotate(glm::dmat4(1.0), ryd, glm::dvec3(0, 1, 0)))) * a;
    const double rxd = std::atan2(undo[1][2], undo[1][1]);
    const double d = 180.0 / 3.14159265358979323846;
    return nlohmann::ordered_json{{"box", {r6(2.0 * box.half_extents.x), r6(2.0 * box.half_extents.y), r6(2.0 * box.half_extents.z)}},
                                  {"position", {r6(box.center.x), r6(box.center.y), r6(box.center.z)}},
                                  {"rotation_degrees", {r6(rxd * d), r6(ryd * d), r6(rzd * d)}}};
  };
  nlohmann::ordered_json obstacles = nlohmann::ordered_json::array();
  for (const learn::SceneBox& b : o.obstacles) {
    nlohmann::ordered_json entry{{"name", b.name}};
    entry.update(boxJson(b.box));
    obstacles.push_back(entry);
  }
  j["obstacles"] = obstacles;
  if (o.goal) j["goal"] = boxJson(*o.goal);
  if (!o.walls.empty()) {
    nlohmann::ordered_json walls = nlohmann::ordered_json::array();
    for (const learn::SceneWall& w : o.walls) {
      nlohmann::ordered_json e = {{"name", w.name},         {"distance", r6(w.distance)}, {"thickness", r6(w.thickness)},
                                  {"width", r6(w.width)},   {"height", r6(w.height)}};
      if (w.doorway) {
        e["doorway"] = {{"width", r6(w.doorway_width)}, {"height", r6(w.doorway_height)}, {"offset", r6(w.doorway_offset)}};
      } else {
        e["doorway"] = false;
      }
      walls.push_back(e);
    }
    j["walls"] = walls;
  }
  // Written only for a start other than the origin facing +Z, so files without one stay as they were.
  if (!learn::startPlacement(o).identity()) {
    j["start"] = {{"position", {r6(o.start_position.x), r6(o.start_position.y), r6(o.start_position.z)}},
                  {"heading_degrees", r6(o.start_heading_degrees)}};
  }
  return j;
}

}  // namespace kine::formats
