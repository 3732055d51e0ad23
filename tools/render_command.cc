// `kine render FILE -o strip.png|strip.svg`: a filmstrip of evenly chosen frames of an
// action.json (the Biped's body boxes, the wall, the door at its angle and the knob, the
// touch and the door's swing marked), a BVH (a box along each bone) or a glTF/GLB (its
// meshes, skinned).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>

#include <glm/gtc/quaternion.hpp>

#include "formats/action_task.h"
#include "formats/atomic_file.h"
#include "formats/gltf_pose.h"
#include "formats/render.h"
#include "kine/fk.h"
#include "kine/roles.h"
#include "learn/bake.h"
#include "tools/commands.h"
#include "tools/output_path.h"
#include "tools/render_file.h"
#include "tools/rig_file.h"

namespace kine::cli {

namespace {

const glm::vec3 kBodyColour(0.35f, 0.50f, 0.78f);
const glm::vec3 kHandColour(0.95f, 0.55f, 0.25f);
const glm::vec3 kWallColour(0.86f, 0.82f, 0.74f);
const glm::vec3 kDoorColour(0.55f, 0.33f, 0.18f);
const glm::vec3 kKnobColour(0.95f, 0.75f, 0.15f);
const glm::vec3 kObstacleColour(0.45f, 0.62f, 0.42f);

void appendObb(const Obb& box, const glm::vec3& colour, formats::RenderRole role, std::vector<formats::RenderTriangle>& out, int object = -1) {
  const glm::vec3 axes[3] = {box.axes[0], box.axes[1], box.axes[2]};
  formats::appendBoxTriangles(box.center, axes, box.half_extents, colour, role, out, object);
}

Obb worldOf(const Transform& t, const Obb& local) {
  Obb w;
  w.center = t.apply(local.center);
  const glm::mat3 r = glm::mat3_cast(t.rotation);
  w.axes = r * local.axes;
  w.half_extents = local.half_extents;
  return w;
}

// A box along each bone of a rig without body boxes: from the joint to each child, as thick
// as a fifth of its length (within 1.5% and 6% of the rig's size). `bone[j]`: the link from
// j's parent to j is a bone (not a joint that moves on its own, as Bandai's hips under a
// still root).
void appendBoneBoxes(const Skeleton& s, const Pose& pose, float rigSize, const std::vector<bool>& bone,
                     std::vector<formats::RenderTriangle>& out) {
  for (int j = 0; j < s.jointCount(); ++j) {
    const int p = s.parent(j);
    if (p < 0 || !bone[j]) continue;
    const glm::vec3 a = pose.world[p].translation, b = pose.world[j].translation;
    const float len = glm::distance(a, b);
    if (len < 1e-4f * rigSize) continue;
    const glm::vec3 along = (b - a) / len;
    glm::vec3 side = std::fabs(along.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
    side = glm::normalize(glm::cross(along, side));
    const glm::vec3 third = glm::cross(along, side);
    const float thick = std::clamp(0.1f * len, 0.0075f * rigSize, 0.03f * rigSize);
    const glm::vec3 axes[3] = {along, side, third};
    formats::appendBoxTriangles(0.5f * (a + b), axes, {0.5f * len, thick, thick}, kBodyColour, formats::RenderRole::kBody, out);
  }
}

// Where a rig faces at its first frame: its left hip to its right, turned a quarter about +Y.
glm::vec3 facing(const Skeleton& s, const Pose& pose) {
  const RoleMap roles = mapRoles(s);
  int l = roles.joint(Role::kThigh, Side::kLeft), r = roles.joint(Role::kThigh, Side::kRight);
  if (l < 0 || r < 0) l = roles.joint(Role::kUpperArm, Side::kLeft), r = roles.joint(Role::kUpperArm, Side::kRight);
  if (l < 0 || r < 0) return {0, 0, 1};
  const glm::vec3 across = pose.world[l].translation - pose.world[r].translation;
  glm::vec3 h = glm::cross(across, glm::vec3(0, 1, 0));
  h.y = 0;
  return glm::length(h) > 1e-6f ? glm::normalize(h) : glm::vec3(0, 0, 1);
}

struct RenderArgs {
  std::string input, out, format, view = "three-quarter", size = "1800x460";
  RigOptions rig;
  int frames = 6;
};

}  // namespace

RenderResult renderFile(const std::string& input, const RenderRequest& request) {
  formats::RenderOptions o;
  o.width = request.width;
  o.height = request.height;
  o.view = request.view;
  std::vector<formats::RenderFrame> frames;
  RenderResult result;
  const bool action = endsWith(input, ".json");
  if (action) {
    const formats::LoadedAction a = formats::loadAction(input);
    learn::BakeReport report;
    const MotionClip clip = learn::bakeRecorded(*a.task, a.file.recorded, {}, &report);
    const Skeleton& s = a.task->skeleton();
    const Scene& scene = a.task->world().scene();
    const int knob = scene.findObject("knob"), door = scene.findObject("door");
    const int hinge = door >= 0 ? scene.objects[door].hinge : -1;
    std::vector<int> keep;
    if (report.touch_frame >= 0) keep.push_back(report.touch_frame);
    if (report.door_open_frame >= 0) keep.push_back(report.door_open_frame);
    const std::vector<int> chosen = formats::chooseFrames(clip.frameCount(), request.frames, keep);
    Pose pose(s);
    std::vector<float> angles(scene.hinges.size(), 0.0f);
    std::vector<glm::vec3> offsets(scene.movers.size(), glm::vec3(0.0f));
    // The user's obstacles near the character's way (within its height of where its root goes)
    // are framed with it; those further away are scenery, drawn but not fitted.
    glm::vec3 wayLo(std::numeric_limits<float>::max()), wayHi(-std::numeric_limits<float>::max());
    for (int f = 0; f < clip.frameCount(); ++f) {
      wayLo = glm::min(wayLo, clip.translation(f, 0));
      wayHi = glm::max(wayHi, clip.translation(f, 0));
    }
    const float reach = a.file.character.height;
    auto nearTheWay = [&](const Obb& box) {
      for (int k = 0; k < 3; k += 2) {
        float extent = 0;
        for (int i = 0; i < 3; ++i) extent += std::fabs(box.axes[i][k]) * box.half_extents[i];
        if (box.center[k] - extent > wayHi[k] + reach || box.center[k] + extent < wayLo[k] - reach) return false;
      }
      return true;
    };
    // The hand of the arm that opens the door, in its own colour.
    const RoleMap roles = mapRoles(s);
    const int hand = roles.joint(Role::kHand, a.file.options.arm);
    for (int f : chosen) {
      poseAtFrame(s, clip, f, pose);
      formats::RenderFrame rf;
      rf.frame = f;
      rf.time_s = clip.frameTime() * f;
      for (int j = 0; j < s.jointCount(); ++j) {
        if (!s.box(j)) continue;
        bool inHand = false;
        for (int p = j; p >= 0 && !inHand; p = s.parent(p)) inHand = p == hand;
        appendObb(worldOf(pose.world[j], *s.box(j)), inHand ? kHandColour : kBodyColour, formats::RenderRole::kBody, rf.triangles);
      }
      for (std::size_t h = 0; h < scene.hinges.size(); ++h) angles[h] = clip.hinge(f, static_cast<int>(h));
      for (std::size_t m = 0; m < scene.movers.size() && static_cast<int>(m) < clip.moverCount(); ++m) offsets[m] = clip.mover(f, static_cast<int>(m));
      for (int i = 0; i < static_cast<int>(scene.objects.size()); ++i) {
        // The door and knob, and the user's obstacles near the way (after them), are framed; the
        // wall is scenery.
        const bool obstacle = i > std::max(knob, door);
        const bool carried = scene.objects[i].mover >= 0;
        const bool doorTask = a.task->kind() == learn::TaskKind::kDoor;
        const bool target = (doorTask && (i == knob || i == door)) || (obstacle && nearTheWay(scene.objects[i].box));
        appendObb(worldBox(scene, i, angles, offsets),
                  carried ? kKnobColour : i == knob ? kKnobColour : i == door ? kDoorColour : obstacle ? kObstacleColour : kWallColour,
                  target ? formats::RenderRole::kTarget : formats::RenderRole::kScenery, rf.triangles, i);
      }
      const float degrees = hinge >= 0 ? glm::degrees(angles[hinge]) : 0.0f;
      if (const std::optional<Obb> goal = inCharacterFrame(a.file.scene).goal) {
        // The goal region's outline on the floor (drawn, as everything here, in the character's frame).
        const Obb& g = *goal;
        formats::RenderMark region;
        const float sx[5] = {-1, 1, 1, -1, -1}, sz[5] = {-1, -1, 1, 1, -1};
        for (int k = 0; k < 5; ++k) {
          glm::vec3 p = g.center + g.axes[0] * (sx[k] * g.half_extents.x) + g.axes[2] * (sz[k] * g.half_extents.z);
          p.y = 0.005f;
          region.line.push_back(p);
        }
        region.label = "goal";
        region.colour = {0.15f, 0.6f, 0.25f};
        rf.marks.push_back(region);
      }
      if (f == report.touch_frame) {
        rf.note = a.task->kind() == learn::TaskKind::kGrab ? "grasp" : "touch";
        rf.highlight = true;
        const int touched = a.task->kind() == learn::TaskKind::kGrab ? scene.findObject(a.file.options.object) : knob;
        if (touched >= 0) {
          rf.marks.push_back({{}, worldBox(scene, touched, angles, offsets).center, a.task->kind() == learn::TaskKind::kGrab ? "grasp" : "touch",
                              {0.85f, 0.15f, 0.1f}});
        }
      }
      if (hinge >= 0 && degrees > 0.5f) {
        // The swing on the floor: an arc from the closed door's free edge to where it is now.
        const SceneHinge& hg = scene.hinges[hinge];
        const Obb closed = scene.objects[door].box;
        glm::vec3 edge = closed.center - hg.pivot;
        edge.y = 0;
        edge = edge * 2.0f;  // the hinge is on one edge: the free edge is twice the centre's distance
        formats::RenderMark arc;
        for (int k = 0; k <= 24; ++k) {
          const float t = angles[hinge] * static_cast<float>(k) / 24.0f;
          glm::vec3 p = hg.pivot + glm::angleAxis(t, hg.axis) * edge;
          p.y = 0.005f;
          arc.line.push_back(p);
        }
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.0f\xC2\xB0", degrees);
        arc.label = buf;
        arc.colour = {0.1f, 0.45f, 0.8f};
        rf.marks.push_back(arc);
        if (rf.note.empty()) rf.note = std::string("door ") + buf;
      }
      frames.push_back(std::move(rf));
    }
    o.heading = {0, 0, 1};
    o.floor_y = 0;
    o.size_hint = a.file.character.height;
    o.title = std::string("kine: ") + learn::controlName(a.file.options.control) + " " + learn::taskKindName(a.task->kind()) + " action";
    result.touch_frame = report.touch_frame;
  } else {
    RigOptions rigOptions = request.rig;
    rigOptions.gltf_units = true;  // a converter's centimetres taken as such (said), as learn and retarget take them
    const Rig rig = loadRig(input, false, rigOptions);
    printNotes(input, rig);
    const float unit = static_cast<float>(rig.metres_per_unit);  // the glTF meshes' unit, metres (the rig is in metres)
    const Skeleton& s = rig.skeleton;
    const MotionClip& clip = rig.clip;
    const std::vector<int> chosen = formats::chooseFrames(clip.frameCount(), request.frames);
    Pose pose(s);
    poseAtFrame(s, clip, 0, pose);
    float lo = pose.world[0].translation.y, hi = lo;
    for (const Transform& t : pose.world) lo = std::min(lo, t.translation.y), hi = std::max(hi, t.translation.y);
    const float size = std::max(hi - lo, 1e-3f);
    o.heading = facing(s, pose);
    // Links whose length changes by more than 5% over the clip are not bones.
    std::vector<float> shortest(s.jointCount(), std::numeric_limits<float>::max()), longest(s.jointCount(), 0.0f);
    for (int f = 0; f < clip.frameCount(); ++f) {
      for (int j = 0; j < s.jointCount(); ++j) {
        const float len = glm::length(clip.translation(f, j));
        shortest[j] = std::min(shortest[j], len);
        longest[j] = std::max(longest[j], len);
      }
    }
    std::vector<bool> bone(s.jointCount());
    for (int j = 0; j < s.jointCount(); ++j) bone[j] = longest[j] <= shortest[j] * 1.05f + 1e-4f * size;
    float floor = std::numeric_limits<float>::max();
    // A glTF is drawn as itself: its meshes at each frame's time, skinned and textured.
    std::optional<formats::GltfScenePose> meshes;
    std::vector<formats::PosedTriangle> posed;
    if (!rig.bvh) {
      formats::GltfPoseOptions po;
      const bool index = !request.rig.animation.empty() &&
                         request.rig.animation.find_first_not_of("0123456789") == std::string::npos && request.rig.animation.size() < 9;
      if (index) po.animation = std::stoi(request.rig.animation);
      else po.animation_name = request.rig.animation;
      meshes.emplace(input, po);
      if (meshes->triangleCount() == 0) meshes.reset();  // a skin without a mesh: its bones
    }
    for (int f : chosen) {
      poseAtFrame(s, clip, f, pose);
      formats::RenderFrame rf;
      rf.frame = f;
      rf.time_s = clip.frameTime() * f;
      if (meshes) {
        meshes->trianglesAt(meshes->startTime() + rf.time_s, posed);
        for (const formats::PosedTriangle& t : posed) {
          // kine's door scene, when the file is one of its exports: the wall is scenery, the
          // door and knob what the action is about.
          const std::string& name = meshes->nodeName(t.node);
          const formats::RenderRole role = name == "wall left" || name == "wall right" || name == "lintel" ? formats::RenderRole::kScenery
                                           : name == "door" || name == "knob"                              ? formats::RenderRole::kTarget
                                                                                                            : formats::RenderRole::kBody;
          rf.triangles.push_back({{unit * t.p[0], unit * t.p[1], unit * t.p[2]}, t.colour, role, t.node});
          for (const glm::vec3& p : t.p) floor = std::min(floor, unit * p.y);
        }
      } else {
        appendBoneBoxes(s, pose, size, bone, rf.triangles);
        for (const Transform& t : pose.world) floor = std::min(floor, t.translation.y);
      }
      frames.push_back(std::move(rf));
    }
    o.floor_y = floor - 0.01f * size;
    o.title = input.substr(input.find_last_of('/') + 1);
  }
  const formats::Picture picture = formats::renderFilmstrip(frames, o);
  result.frames = static_cast<int>(frames.size());
  for (const formats::RenderFrame& f : frames) result.frame_numbers.push_back(f.frame);
  result.bytes = request.svg ? formats::pictureSvg(picture) : formats::picturePng(picture);
  return result;
}

Runner addRenderCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("render", "Draw a filmstrip of an action.json, BVH or glTF/GLB as PNG or SVG");
  auto a = std::make_shared<RenderArgs>();
  cmd->add_option("file", a->input, "An action.json (kine learn), a .bvh, or a .gltf/.glb")->required();
  cmd->add_option("-o,--out", a->out, "strip.png or strip.svg")->required();
  cmd->add_option("--format", a->format, "png or svg; when not given, the output's extension");
  cmd->add_option("--frames", a->frames, "How many frames, evenly chosen, the first and the last among them, then the touch and the door opened")
      ->check(integerIn(1, 64))
      ->capture_default_str();
  cmd->add_option("--size", a->size, "Size of the whole strip in pixels, WIDTHxHEIGHT (64 to 16384 each)")->capture_default_str();
  cmd->add_option("--view", a->view, "front (the character faces you), side (from its right) or three-quarter (behind its right shoulder)")
      ->capture_default_str();
  addRigOptions(*cmd, a->rig);
  cmd->add_option("--animation", a->rig.animation, "glTF: the animation to draw, by name or index (default: the first)");
  return [a] {
    const std::string format = checkOutputFormat("-o", a->out, a->format, {"png", "svg"});
    checkOutputsAreNotInputs("-o", {a->out}, {a->input});
    RenderRequest r;
    r.frames = a->frames;
    r.view = formats::parseRenderView(a->view);
    r.svg = format == "svg";
    r.rig = a->rig;
    int w = 0, h = 0;
    char tail = 0;
    if (std::sscanf(a->size.c_str(), "%dx%d%c", &w, &h, &tail) != 2 || w < 64 || w > 16384 || h < 64 || h > 16384) {
      throw std::invalid_argument("--size: expected WIDTHxHEIGHT in pixels, 64 to 16384 each (1800x460), got '" + a->size + "'");
    }
    r.width = w;
    r.height = h;
    const RenderResult result = renderFile(a->input, r);
    formats::writeFileAtomically(a->out, result.bytes);
    std::string list;
    for (int f : result.frame_numbers) list += (list.empty() ? "" : ", ") + std::to_string(f);
    std::string touch;
    if (result.touch_frame >= 0) {
      const bool drawn = std::find(result.frame_numbers.begin(), result.frame_numbers.end(), result.touch_frame) != result.frame_numbers.end();
      touch = ", touch at frame " + std::to_string(result.touch_frame) + (drawn ? "" : " (not drawn: the first and last frames come first; --frames 3 or more)");
    }
    std::cout << "wrote " << a->out << ": " << result.frames << (result.frames == 1 ? " frame (" : " frames (") << list << ")" << touch << ", " << w
              << "x" << h << "\n";
    return kExitOk;
  };
}

}  // namespace kine::cli
