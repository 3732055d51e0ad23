// `kine inspect FILE [--world] [--json] [--verify]`: what a BVH or action.json holds; with
// --world, the world position of every joint at every frame in the file's own axes and units;
// with --verify (an action.json), its actions re-simulated on the task its options make and
// every recorded pose compared with the simulation (exit 1 when one differs).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string_view>

#include <nlohmann/json.hpp>

#include "formats/action_task.h"
#include "formats/bvh.h"
#include "formats/gltf.h"
#include "formats/input_error.h"
#include "formats/input_file.h"
#include "formats/text.h"
#include "kine/rig/body_measure.h"
#include "kine/rig/roles.h"
#include "learn/bake.h"
#include "tools/commands.h"
#include "tools/rig_file.h"

namespace kine::cli {

namespace {
struct InspectArgs {
  std::string file;
  bool world = false, json = false, roles = false, verify = false;
  RigOptions rig;
};

double round6(double v) {
  const double r = std::round(v * 1e6) / 1e6;
  return r == 0.0 ? 0.0 : r;
}

// How tall the rig stands, for every format: measured by role in the rest pose (kine/body_measure)
// when the body roles are there, else the rest pose's largest extent; metres, and the file's units.
struct RigHeight {
  double metres = 0.0;
  bool by_roles = false;
};
RigHeight rigHeight(const Skeleton& s, double metresPerUnit) {
  RigHeight h;
  const RoleMap roles = mapRoles(s);
  try {
    requireBodyRoles(s, roles);
    h.metres = measureBody(s, roles).height * metresPerUnit;
    h.by_roles = true;
  } catch (const std::invalid_argument&) {
    h.metres = rigSize(s) * metresPerUnit;
  }
  return h;
}
// A BVH's up axis, from its rest pose: a rig that stands along Z (legs down -Z) is Z-up, as
// Blender's exporter writes an armature built in Blender.
std::string bvhUp(const Skeleton& s) { return restStandsAlongZ(s) ? "+Z" : "+Y"; }
std::string heightLine(const RigHeight& h, const std::string& units, const std::string& up) {
  char buf[240];
  std::snprintf(buf, sizeof buf, "  height %.3f m (%s), %s%s%s up%s\n", h.metres,
                h.by_roles ? "measured by joint role in the rest pose" : "the rest pose's extent: no body roles", units.c_str(), units.empty() ? "" : ", ", up.c_str(),
                up == "+Z" ? " (the rest stands along Z, where kine's readers take +Y up)" : "");
  return buf;
}

// The hips' way over the ground (the plane across the up axis), in metres: the path sums the
// distances between successive frames, the net displacement is the first frame to the last. A
// clip whose hips go 0.46 m forward and back has a path of 0.92 m and a net displacement of 0.
struct HipsTravel {
  int joint = -1;  // -1: no hips role
  double path_m = 0.0, net_m = 0.0;
};
HipsTravel hipsTravel(const Skeleton& s, const MotionClip& clip, double metresPerUnit, bool zUp) {
  HipsTravel t;
  t.joint = mapRoles(s).joint(Role::kHips);
  if (t.joint < 0 || clip.frameCount() == 0) return t;
  const auto ground = [zUp](const glm::vec3& p) { return zUp ? glm::dvec2(p.x, p.y) : glm::dvec2(p.x, p.z); };
  Pose pose(s);
  poseAtFrame(s, clip, 0, pose);
  const glm::dvec2 first = ground(pose.world[t.joint].translation);
  glm::dvec2 previous = first;
  for (int f = 1; f < clip.frameCount(); ++f) {
    poseAtFrame(s, clip, f, pose);
    const glm::dvec2 here = ground(pose.world[t.joint].translation);
    t.path_m += glm::length(here - previous);
    previous = here;
  }
  t.net_m = glm::length(previous - first) * metresPerUnit;
  t.path_m *= metresPerUnit;
  return t;
}
std::string hipsLine(const Skeleton& s, const HipsTravel& t) {
  if (t.joint < 0) return "";
  char buf[320];
  std::snprintf(buf, sizeof buf, "  hips (%s) over the ground: path %.2f m, net displacement %.2f m (first frame to last)\n",
                formats::terminalText(s.name(t.joint)).c_str(), t.path_m, t.net_m);
  return buf;
}
nlohmann::ordered_json hipsJson(const Skeleton& s, const HipsTravel& t) {
  if (t.joint < 0) return nullptr;
  return {{"joint", s.name(t.joint)}, {"path_m", round6(t.path_m)}, {"net_displacement_m", round6(t.net_m)}};
}

// --world --json (only together): world positions per frame; --roles: the role map.
// Returns true when one of them was asked for and printed.
nlohmann::ordered_json worldJson(const Skeleton& s, const MotionClip& clip);
bool printRequested(const InspectArgs& a, const Skeleton& s, const MotionClip& clip) {
  if (a.roles) {
    std::cout << formats::terminalText(a.file) << ": roles\n";
    const std::string roles = describeRoles(s, mapRoles(s));
    for (std::size_t at = 0; at < roles.size();) {  // each line made safe, the line breaks kept
      const std::size_t end = std::min(roles.find('\n', at), roles.size());
      std::cout << formats::terminalText(std::string_view(roles).substr(at, end - at)) << "\n";
      at = end + 1;
    }
    return true;
  }
  if (a.world) {
    if (!a.json) throw std::invalid_argument("--world: expected --json with it (the positions are printed as JSON)");
    std::cout << worldJson(s, clip).dump() << "\n";
    return true;
  }
  return false;
}

nlohmann::ordered_json worldJson(const Skeleton& s, const MotionClip& clip) {
  nlohmann::ordered_json j;
  j["joints"] = s.names();
  j["frame_time"] = clip.frameTime();
  const std::vector<glm::vec3> w = worldPositions(s, clip);
  nlohmann::ordered_json frames = nlohmann::ordered_json::array();
  for (int f = 0; f < clip.frameCount(); ++f) {
    nlohmann::ordered_json frame = nlohmann::ordered_json::array();
    for (int k = 0; k < s.jointCount(); ++k) {
      const glm::vec3& p = w[static_cast<std::size_t>(f) * s.jointCount() + k];
      frame.push_back({round6(p.x), round6(p.y), round6(p.z)});
    }
    frames.push_back(frame);
  }
  j["frames"] = frames;
  return j;
}
// kine inspect FILE.bvh.
int inspectBvh(const InspectArgs* a) {
  const formats::BvhFile bvh = formats::parseBvh(formats::readText(a->file), a->file);
  formats::BvhReadOptions o;
  o.metres_per_unit = 1.0;  // --world: the file's own units
  formats::BvhAnimation anim;
  std::string units;
  double metresPerUnit = 0;
  try {
    anim = formats::toAnimation(bvh, o);
    if (!a->rig.units.empty()) {
      metresPerUnit = formats::parseRigUnits(a->rig.units);
      units = "units: " + a->rig.units + " (--units)";
    } else {
      const formats::BvhUnitsGuess g = formats::guessBvhUnits(bvh);
      metresPerUnit = g.metres_per_unit;
      units = formats::describeUnits(g);
    }
  } catch (const std::invalid_argument& e) {
    if (a->rig.units.empty() && std::string(e.what()).find("BVH:") == 0) throw formats::InputError(a->file + ": " + e.what());
    throw;
  }
  if (printRequested(*a, anim.skeleton, anim.clip)) return kExitOk;
  const HipsTravel travel = hipsTravel(anim.skeleton, anim.clip, metresPerUnit, bvhUp(anim.skeleton) == "+Z");
  int endSites = 0;
  for (const formats::BvhJoint& j : bvh.joints) endSites += j.end_site;
  if (a->json) {
    nlohmann::ordered_json j;
    j["format"] = "bvh";
    j["joints"] = anim.skeleton.names();
    j["end_sites"] = endSites;
    j["channels"] = bvh.channel_count;
    j["frames"] = bvh.frames;
    j["frame_time"] = bvh.frame_time;
    j["metres_per_unit"] = metresPerUnit;
    j["units"] = units;
    j["height_m"] = round6(rigHeight(anim.skeleton, metresPerUnit).metres);
    j["up"] = bvhUp(anim.skeleton);
    std::vector<std::string> moving;
    for (int k = 0; k < anim.skeleton.jointCount(); ++k) {
      if (anim.clip.hasTranslation(k)) moving.push_back(anim.skeleton.name(k));
    }
    j["translated_joints"] = moving;
    j["hips"] = hipsJson(anim.skeleton, travel);
    std::cout << j.dump(2) << "\n";
  } else {
    std::printf("%s: BVH, %d joints and %d end sites, %d channels a frame, %d frames at %.6g s (%.2f s), root %s\n",
                a->file.c_str(), static_cast<int>(bvh.joints.size()) - endSites, endSites, bvh.channel_count,
                bvh.frames, bvh.frame_time, bvh.frames > 0 ? (bvh.frames - 1) * bvh.frame_time : 0.0,
                formats::terminalText(bvh.joints[0].name).c_str());
    std::printf("  %s\n", units.c_str());
    std::printf("%s", heightLine(rigHeight(anim.skeleton, metresPerUnit), "", bvhUp(anim.skeleton)).c_str());
    // Where the locomotion is: position channels whose values move, and the hips' way.
    const int n = anim.skeleton.jointCount(), last = anim.clip.frameCount() - 1;
    std::string moving;
    int withChannels = 0;
    for (int k = 0; k < n; ++k) {
      if (!anim.clip.hasTranslation(k)) continue;
      ++withChannels;
      bool moves = false;
      for (int f = 1; f <= last && !moves; ++f) moves = glm::distance(anim.clip.translation(f, k), anim.clip.translation(0, k)) > 1e-9f;
      if (moves) moving += (moving.empty() ? "" : ", ") + formats::terminalText(anim.skeleton.name(k));
    }
    std::printf("  position channels on %d joint%s; moving: %s\n", withChannels, withChannels == 1 ? "" : "s",
                moving.empty() ? "none" : moving.c_str());
    std::printf("%s", hipsLine(anim.skeleton, travel).c_str());
  }
  return kExitOk;
}

// kine inspect FILE.gltf or FILE.glb.
int inspectGltf(const InspectArgs* a) {
  formats::GltfReadOptions go;
  go.skin = a->rig.skin;
  const formats::GltfAnimation anim = formats::readGltf(a->file, go);
  if (!anim.skin_note.empty()) std::cerr << a->file << ": " << anim.skin_note << "\n";
  if (!anim.pose_note.empty()) std::cerr << a->file << ": " << anim.pose_note << "\n";
  if (!anim.time_note.empty()) std::cerr << a->file << ": " << anim.time_note << "\n";
  if (printRequested(*a, anim.skeleton, anim.clip)) return kExitOk;
  const std::vector<formats::GltfAnimationInfo> animations = formats::listGltfAnimations(a->file);
  // glTF is in metres; a rig that is no human height in them but is one in a standard unit
  // (a converter's centimetres) is said in that unit, as learn, retarget and export take it.
  RigHeight height = rigHeight(anim.skeleton, 1.0);
  double metresPerUnit = 1.0;
  std::string unitName = "m", units = "metres (glTF)";
  if (height.metres < formats::kPlausibleHeightMin || height.metres > formats::kPlausibleHeightMax) {
    const formats::BvhUnitsGuess g = formats::guessUnitsOfSize(height.metres);
    if (!g.name.empty() && g.metres_per_unit != 1.0) {
      char buf[200];
      std::snprintf(buf, sizeof buf, "%s, not glTF's metres (guessed from a %.1f-unit tall rig, as learn, retarget and export take it)", g.name.c_str(),
                    height.metres);
      units = buf;
      unitName = g.name;
      height.metres *= g.metres_per_unit;
      metresPerUnit = g.metres_per_unit;
    }
  }
  const HipsTravel travel = anim.animated ? hipsTravel(anim.skeleton, anim.clip, metresPerUnit, false) : HipsTravel{};
  if (a->json) {
    nlohmann::ordered_json j;
    j["format"] = endsWith(a->file, ".glb") ? "glb" : "gltf";
    j["joints"] = anim.skeleton.names();
    j["animated"] = anim.animated;
    j["frames"] = anim.clip.frameCount();
    j["frame_time"] = anim.clip.frameTime();
    j["skin"] = anim.skin;
    j["skins"] = anim.skins;
    j["height_m"] = round6(height.metres);
    j["units"] = unitName;
    j["up"] = "+Y";
    j["start_time"] = anim.start_time;
    j["hips"] = hipsJson(anim.skeleton, travel);
    nlohmann::ordered_json list = nlohmann::ordered_json::array();
    for (const formats::GltfAnimationInfo& info : animations) {
      list.push_back({{"name", info.name}, {"duration_seconds", info.duration_s}, {"channels", info.channels}});
    }
    j["animations"] = list;
    std::cout << j.dump(2) << "\n";
  } else {
    std::printf("%s: glTF, skin %d of %d: %d joints (root %s), %s\n", a->file.c_str(), anim.skin, anim.skins, anim.skeleton.jointCount(),
                formats::terminalText(anim.skeleton.name(0)).c_str(),
                anim.animated ? (std::to_string(anim.clip.frameCount()) + " frames at " + std::to_string(anim.clip.frameTime()) + " s").c_str()
                              : "no animation");
    std::printf("%s", heightLine(height, units, "+Y (glTF)").c_str());
    std::printf("%s", hipsLine(anim.skeleton, travel).c_str());
    std::printf("  %zu animation%s%s\n", animations.size(), animations.size() == 1 ? "" : "s", animations.empty() ? "" : ":");
    for (std::size_t k = 0; k < animations.size(); ++k) {
      std::printf("    %zu '%s': %.2f s, %d channels\n", k, formats::terminalText(animations[k].name).c_str(), animations[k].duration_s, animations[k].channels);
    }
  }
  return kExitOk;
}

// kine inspect action.json (--verify: re-simulated on its task).
int inspectAction(const InspectArgs* a) {
  const formats::LoadedAction action = formats::loadAction(a->file);
  learn::BakeReport report;
  const MotionClip clip = learn::bakeRecorded(*action.task, action.file.recorded, {}, &report);
  if (printRequested(*a, action.task->skeleton(), clip)) return kExitOk;
  const HipsTravel travel = hipsTravel(action.task->skeleton(), clip, 1.0, false);
  std::string names;
  for (std::size_t k = 0; k < action.file.recorded.actions.size(); ++k) {
    names += (k ? ", " : "") + action.task->action(action.file.recorded.actions[k]).name;
  }
  learn::Verification verified;
  if (a->verify) {
    verified = learn::verifyRecorded(*action.task, action.file.recorded);
    // The motion as the bake plays it: a collision between two states fails it too.
    if (verified.ok && report.first_collision_frame >= 0) {
      verified.ok = false;
      verified.step = -1;
      verified.why = "the baked motion collides at frame " + std::to_string(report.first_collision_frame) + " (" +
                     formats::terminalText(report.first_collision) + ")";
    }
  }
  if (a->json) {
    nlohmann::ordered_json j;
    j["format"] = "kine-action";
    j["version"] = action.file.version;
    j["control"] = learn::controlName(action.file.options.control);
    j["solved"] = action.file.solved;
    j["actions"] = static_cast<int>(action.file.recorded.actions.size());
    j["frames"] = report.frames;
    j["frame_time"] = clip.frameTime();
    j["duration_seconds"] = report.duration_seconds;
    j["height_m"] = round6(rigHeight(action.task->skeleton(), 1.0).metres);
    j["units"] = "m";
    j["up"] = "+Y";
    j["collision_free"] = report.first_collision_frame < 0;
    if (report.first_collision_frame >= 0) j["first_collision_frame"] = report.first_collision_frame, j["first_collision"] = report.first_collision;
    j["touch_frame"] = report.touch_frame;
    j["door_open_frame"] = report.door_open_frame;
    j["max_foot_slide_m"] = report.max_foot_slide_m;
    j["hips"] = hipsJson(action.task->skeleton(), travel);
    if (a->verify) {
      j["verified"] = verified.ok;
      if (!verified.ok && verified.step >= 0) j["verify_step"] = verified.step;
      if (!verified.ok && verified.step < 0) j["verify_frame"] = report.first_collision_frame;
      if (!verified.ok) j["verify_error"] = verified.why;
    }
    std::cout << j.dump(2) << "\n";
  } else {
    std::printf("%s: kine action, %s control, %s, %zu actions: %s\n  baked: %d frames at 30 fps (%.2f s), %s, foot slide %.4f m\n",
                a->file.c_str(), learn::controlName(action.file.options.control), action.file.solved ? "solved" : "NOT solved",
                action.file.recorded.actions.size(), names.c_str(), report.frames, report.duration_seconds,
                report.first_collision_frame < 0
                    ? "collision-free"
                    : ("COLLISION at frame " + std::to_string(report.first_collision_frame) + ": " + formats::terminalText(report.first_collision)).c_str(),
                report.max_foot_slide_m);
    std::printf("%s", heightLine(rigHeight(action.task->skeleton(), 1.0), "metres", "+Y").c_str());
    std::printf("%s", hipsLine(action.task->skeleton(), travel).c_str());
    if (a->verify && verified.ok) {
      std::printf("  verified: the %zu actions re-simulated on the task give every recorded pose (joints within 0.001 degrees, "
                  "root%s within 0.1 mm)%s\n",
                  action.file.recorded.actions.size(), action.task->kind() == learn::TaskKind::kGrab ? " and object" : "",
                  verified.solution.reaches_goal ? " and reach the goal" : "");
    }
  }
  if (a->verify && !verified.ok) {
    std::fprintf(stderr, "kine inspect: %s: does not verify: %s\n", a->file.c_str(), verified.why.c_str());
    return kExitFailed;
  }
  return kExitOk;
}

}  // namespace

Runner addInspectCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("inspect", "Describe a .bvh, .gltf, .glb or action.json; --world gives joint positions per frame");
  auto a = std::make_shared<InspectArgs>();
  cmd->add_option("file", a->file, "A .bvh, .gltf or .glb file, or an action.json")->required();
  cmd->add_flag("--world", a->world, "World joint positions at every frame (file's axes and units)");
  cmd->add_flag("--json", a->json, "Print JSON");
  cmd->add_flag("--verify", a->verify,
                "action.json: re-simulate its actions on the task and check every recorded pose (exit 1 when one differs)");
  cmd->add_flag("--roles", a->roles, "Which joints map to which body roles (for retargeting), found by name or by structure, and which are left over");
  addRigOptions(*cmd, a->rig);
  return [a]() {
    if (a->verify && !endsWith(a->file, ".json")) throw std::invalid_argument("--verify: expected an action.json, got '" + a->file + "'");
    if (endsWith(a->file, ".bvh")) return inspectBvh(a.get());
    if (endsWith(a->file, ".gltf") || endsWith(a->file, ".glb")) return inspectGltf(a.get());
    if (endsWith(a->file, ".json")) return inspectAction(a.get());
    throw std::invalid_argument("expected a .bvh, .gltf, .glb or action .json file, got '" + a->file + "'");
  };
}

}  // namespace kine::cli
