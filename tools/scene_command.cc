// `kine scene inspect FILE [--json]`: what a scene file builds: the door, its wall and knob,
// and every obstacle as the boxes that collide, with how tightly a mesh's boxes fit it.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "formats/scene_json.h"
#include "kine/scene.h"
#include "learn/door_scene.h"
#include "tools/commands.h"

namespace kine::cli {

namespace {

struct SceneArgs {
  std::string file;
  bool json = false;
};

nlohmann::ordered_json vec(const glm::vec3& v) {
  auto r = [](float x) { return std::round(static_cast<double>(x) * 1e5) / 1e5; };
  return {r(v.x), r(v.y), r(v.z)};
}

std::string text(const char* format, double a, double b = 0, double c = 0) {
  char buf[96];
  std::snprintf(buf, sizeof buf, format, a, b, c);
  return buf;
}

}  // namespace

Runner addSceneCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("scene", "Scene files: what they build");
  cmd->require_subcommand(1);
  CLI::App* inspect = cmd->add_subcommand("inspect", "The objects a scene file builds, and how tightly a mesh's boxes fit it");
  auto a = std::make_shared<SceneArgs>();
  inspect->add_option("file", a->file, "A scene file (kine-scene JSON)")->required();
  inspect->add_flag("--json", a->json, "Print JSON");
  return [a] {
    const formats::SceneFile file = formats::readSceneFile(a->file);
    // In the room's frame: where the file puts the start, the door stands wall_distance ahead of it.
    const Placement start = learn::startPlacement(file.options);
    const Scene scene = placed(learn::makeDoorScene(file.options), start);
    if (a->json) {
      nlohmann::ordered_json j;
      j["file"] = a->file;
      j["version"] = file.version;
      j["start"] = {{"position", vec(file.options.start_position)}, {"heading_degrees", file.options.start_heading_degrees}};
      nlohmann::ordered_json objects = nlohmann::ordered_json::array();
      for (const SceneObject& o : scene.objects) {
        objects.push_back({{"name", o.name},
                           {"center", vec(o.box.center)},
                           {"size", vec(2.0f * o.box.half_extents)},
                           {"axes", {vec(o.box.axes[0]), vec(o.box.axes[1]), vec(o.box.axes[2])}},
                           {"hinged", o.hinge >= 0}});
      }
      j["objects"] = objects;
      if (file.options.goal) {
        const Obb& g = *file.options.goal;
        j["goal"] = {{"center", {g.center.x, g.center.y, g.center.z}},
                     {"size", {2 * g.half_extents.x, 2 * g.half_extents.y, 2 * g.half_extents.z}}};
      } else {
        j["goal"] = nullptr;
      }
      nlohmann::ordered_json meshes = nlohmann::ordered_json::array();
      for (const formats::SceneMeshReport& m : file.meshes) {
        nlohmann::ordered_json parts = nlohmann::ordered_json::array();
        for (const auto& p : m.parts) {
          parts.push_back({{"triangles", p.triangles}, {"boxes", p.boxes}, {"hull_volume", p.hull_volume}, {"box_volume", p.box_volume},
                           {"tightness", p.tightness}, {"one_box_tightness", p.one_box_tightness}});
        }
        meshes.push_back({{"name", m.name}, {"file", m.file}, {"triangles", m.triangles}, {"parts", parts}});
      }
      j["meshes"] = meshes;
      std::cout << j.dump(2) << "\n";
      return kExitOk;
    }
    const learn::DoorSceneOptions& d = file.options;
    std::cout << a->file << ": kine scene" << (file.version ? ", version " + std::to_string(file.version) : std::string(" (flat form)")) << "\n";
    std::cout << "  wall " << text("%.2f m ahead, %.2f m thick, %.2f m wide", d.wall_distance, d.wall_thickness, d.wall_width) << ", "
              << text("%.2f m high", d.wall_height) << "\n";
    std::cout << "  door " << text("%.2f x %.2f m", d.door_width, d.door_height) << ", hinged on the " << (d.hinge_on_left ? "left" : "right")
              << text(", opens up to %.0f degrees ", d.max_open_degrees) << (d.swing_toward ? "toward the character (pulled)" : "away") << text("; knob %.2f m high", d.knob_height) << "\n";
    if (!start.identity()) {
      glm::vec3 facing = start.direction(glm::vec3(0, 0, 1));
      for (int k = 0; k < 3; ++k) facing[k] = std::fabs(facing[k]) < 5e-4f ? 0.0f : facing[k];  // no "-0.000"
      std::cout << "  start " << text("at (%.3f, %.3f, %.3f)", d.start_position.x, d.start_position.y, d.start_position.z)
                << text(", heading %.1f degrees", d.start_heading_degrees, 0, 0) << text(" (facing %.3f, %.3f, %.3f)", facing.x, facing.y, facing.z)
                << "; positions below are the room's\n";
    }
    std::cout << "  " << scene.objects.size() << " objects:\n";
    for (const SceneObject& o : scene.objects) {
      std::cout << "    " << o.name << ": " << text("at (%.3f, %.3f, %.3f)", o.box.center.x, o.box.center.y, o.box.center.z) << ", "
                << text("%.3f x %.3f x %.3f m", 2 * o.box.half_extents.x, 2 * o.box.half_extents.y, 2 * o.box.half_extents.z)
                << (o.hinge >= 0 ? ", on the door's hinge" : "") << "\n";
    }
    if (d.goal) {
      std::cout << "  goal region: " << text("at (%.3f, %.3f, %.3f)", d.goal->center.x, d.goal->center.y, d.goal->center.z) << ", "
                << text("%.3f x %.3f x %.3f m", 2 * d.goal->half_extents.x, 2 * d.goal->half_extents.y, 2 * d.goal->half_extents.z)
                << " (the door task ends with the character standing in it)\n";
    } else {
      std::cout << "  goal: through the doorway\n";
    }
    for (const formats::SceneMeshReport& m : file.meshes) {
      std::cout << "  mesh '" << m.name << "' (" << m.file << "): " << m.triangles << " triangles, " << m.parts.size()
                << (m.parts.size() == 1 ? " part" : " parts") << "\n";
      for (std::size_t p = 0; p < m.parts.size(); ++p) {
        const auto& part = m.parts[p];
        std::cout << "    part " << p + 1 << ": " << part.triangles << " triangles, " << part.boxes << (part.boxes == 1 ? " box" : " boxes")
                  << text(", tightness %.2f (boxes %.4f m^3 over a convex hull of %.4f m^3", part.tightness, part.box_volume, part.hull_volume)
                  << text("; one box: %.2f)", part.one_box_tightness) << "\n";
      }
    }
    return kExitOk;
  };
}

}  // namespace kine::cli
