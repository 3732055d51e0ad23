// `kine render FILE -o strip.png|strip.svg`: a filmstrip of evenly chosen frames of an
// action.json (the Biped's body boxes, the wall, the door at its angle and the knob, the
// touch and the door's swing marked), a BVH (a box along each bone) or a glTF/GLB (its
// meshes, skinned). The pictures are render/'s; this file reads the input and says what is
// in each frame.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>

#include "formats/action_task.h"
#include "formats/atomic_file.h"
#include "formats/gltf_pose.h"
#include "kine/fk.h"
#include "kine/rig/roles.h"
#include "learn/bake.h"
#include "learn/door_scene.h"
#include "render/filmstrip.h"
#include "render/png.h"
#include "render/scene_triangles.h"
#include "render/svg.h"
#include "tools/commands.h"
#include "tools/output_path.h"
#include "tools/render_file.h"
#include "tools/rig_file.h"

namespace kine::cli {

namespace {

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

// The frames of an action.json: the body, the scene at each frame's hinge angles and mover
// offsets, the goal, the touch and the door's swing; sets the options' framing and title.
std::vector<render::Frame> actionFrames(const std::string& input, int frameCount, render::FilmstripOptions& o, RenderResult& result) {
  std::vector<render::Frame> frames;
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
  const std::vector<int> chosen = render::chooseFrames(clip.frameCount(), frameCount, keep);
  Pose pose(s);
  std::vector<float> angles(scene.hinges.size(), 0.0f);
  std::vector<glm::vec3> offsets(scene.movers.size(), glm::vec3(0.0f));
  // The user's obstacles near the character's way (within its height of where its root goes)
  // are framed with it; those further away are scenery, drawn but not fitted.
    const float reach = a.file.character.height;
  const bool doorTask = a.task->kind() == learn::TaskKind::kDoor;
  const std::vector<bool> framed = render::framedObjects(scene, clip, doorTask, reach);
  // The hand of the arm that opens the door, in its own colour.
  const RoleMap roles = mapRoles(s);
    const int hand = roles.joint(Role::kHand, a.file.options.arm);
  for (int f : chosen) {
    poseAtFrame(s, clip, f, pose);
    render::Frame rf;
    rf.frame = f;
    rf.time_s = clip.frameTime() * f;
    render::appendBodyTriangles(s, pose, hand, rf.triangles);
    for (std::size_t h = 0; h < scene.hinges.size(); ++h) angles[h] = clip.hinge(f, static_cast<int>(h));
    for (std::size_t m = 0; m < scene.movers.size() && static_cast<int>(m) < clip.moverCount(); ++m) offsets[m] = clip.mover(f, static_cast<int>(m));
    render::appendSceneTriangles(scene, angles, offsets, framed, rf.triangles);
    const float degrees = hinge >= 0 ? glm::degrees(angles[hinge]) : 0.0f;
    // The goal region's outline on the floor (drawn, as everything here, in the character's frame).
    if (const std::optional<Obb> goal = learn::inCharacterFrame(a.file.scene).goal) rf.marks.push_back(render::goalOutline(*goal));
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
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.0f\xC2\xB0", degrees);
      rf.marks.push_back(render::doorSwing(scene, door, angles[hinge], buf));
      if (rf.note.empty()) rf.note = std::string("door ") + buf;
    }
    frames.push_back(std::move(rf));
  }
  o.heading = {0, 0, 1};
  o.floor_y = 0;
    o.size_hint = a.file.character.height;
    o.title = std::string("kine: ") + learn::controlName(a.file.options.control) + " " + learn::taskKindName(a.task->kind()) + " action";
  result.touch_frame = report.touch_frame;
  return frames;
}

// Links whose length changes by more than 5% over the clip are not bones (`size`: the rig's height).
std::vector<bool> bonesOf(const Skeleton& s, const MotionClip& clip, float size) {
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
  return bone;
}

// The frames of a BVH (its bones as boxes) or a glTF/GLB (its meshes, skinned, or without a
// mesh its bones); sets the options' heading, floor and title.
std::vector<render::Frame> rigFrames(const std::string& input, const RenderRequest& request, render::FilmstripOptions& o) {
  std::vector<render::Frame> frames;
  RigOptions rigOptions = request.rig;
  rigOptions.gltf_units = true;  // a converter's centimetres taken as such (said), as learn and retarget take them
  const Rig rig = loadRig(input, false, rigOptions);
  printNotes(input, rig);
  const float unit = static_cast<float>(rig.metres_per_unit);  // the glTF meshes' unit, metres (the rig is in metres)
  const Skeleton& s = rig.skeleton;
  const MotionClip& clip = rig.clip;
  const std::vector<int> chosen = render::chooseFrames(clip.frameCount(), request.frames);
  Pose pose(s);
  poseAtFrame(s, clip, 0, pose);
  float lo = pose.world[0].translation.y, hi = lo;
  for (const Transform& t : pose.world) lo = std::min(lo, t.translation.y), hi = std::max(hi, t.translation.y);
  const float size = std::max(hi - lo, 1e-3f);
  o.heading = facing(s, pose);
  const std::vector<bool> bone = bonesOf(s, clip, size);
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
    render::Frame rf;
    rf.frame = f;
    rf.time_s = clip.frameTime() * f;
    if (meshes) {
      meshes->trianglesAt(meshes->startTime() + rf.time_s, posed);
      render::appendMeshTriangles(*meshes, posed, unit, rf.triangles, floor);
    } else {
      render::appendBoneTriangles(s, pose, size, bone, rf.triangles);
      for (const Transform& t : pose.world) floor = std::min(floor, t.translation.y);
    }
    frames.push_back(std::move(rf));
  }
  o.floor_y = floor - 0.01f * size;
  o.title = input.substr(input.find_last_of('/') + 1);
  return frames;
}

}  // namespace

RenderResult renderFile(const std::string& input, const RenderRequest& request) {
  render::FilmstripOptions o;
  o.width = request.width;
  o.height = request.height;
  o.view = request.view;
  RenderResult result;
  const std::vector<render::Frame> frames =
      endsWith(input, ".json") ? actionFrames(input, request.frames, o, result) : rigFrames(input, request, o);
  const render::Filmstrip strip = render::renderFilmstrip(frames, o);
  result.frames = static_cast<int>(frames.size());
  for (const render::Frame& f : frames) result.frame_numbers.push_back(f.frame);
  result.bytes = request.svg ? render::pictureSvg(strip.picture) : render::picturePng(strip.picture);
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
    r.view = render::parseView(a->view);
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
