// `kine retarget SOURCE --to TARGET -o OUT.bvh|.glb|.gltf [--map FILE]`: move a learned action (or a
// BVH or glTF motion) onto another skeleton, mapping joints by role. A glTF target is the
// user's character: the output is that file whole with the motion as one more animation.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

#include "formats/action_task.h"
#include "formats/atomic_file.h"
#include "formats/bvh.h"
#include "formats/gltf.h"
#include "formats/gltf_character.h"
#include "formats/input_error.h"
#include "formats/json_input.h"
#include "learn/door_task.h"
#include "kine/biped.h"
#include "kine/rig/body_measure.h"
#include "kine/fk.h"
#include "kine/rig/retarget.h"
#include "kine/scene.h"
#include "learn/bake.h"
#include "tools/commands.h"
#include "tools/output_path.h"
#include "tools/rig_file.h"

#include <nlohmann/json.hpp>

namespace kine::cli {

namespace {

std::vector<std::pair<std::string, std::string>> readMapping(const std::string& path) {
  const std::string text = formats::readText(path);
  const nlohmann::json j = formats::parseJson(text, path);
  if (!j.is_object()) throw formats::InputError(path + ":1:1: expected an object {\"joint name\": \"role\"}, found " + std::string(j.type_name()));
  std::vector<std::pair<std::string, std::string>> out;
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (!it.value().is_string()) {
      throw formats::InputError(path + ":" + formats::keyPosition(text, it.key()) + ": expected a role name for '" + it.key() +
                                "', found " + it.value().type_name());
    }
    out.emplace_back(it.key(), it.value().get<std::string>());
  }
  return out;
}

struct RetargetArgs {
  std::string source, target, out, map = "auto", name, replace;
  bool contacts = false, json = false, with_scene = false, force = false;
  RigOptions target_rig, source_rig;
};

// The largest height over a clip (highest joint above the lowest, each frame) over the same
// of the rest pose: how tall the motion shows the rig against how tall it stands. 0 when the
// rest does not stand upright (bones along X) or lacks the body roles: then there is no
// standing height of the same kind to compare with.
float heightInMotion(const Skeleton& s, const RoleMap& roles, const MotionClip& clip) {
  try {
    requireBodyRoles(s, roles);
    if (!measureBody(s, roles).upright) return 0.0f;
  } catch (const std::invalid_argument&) {
    return 0.0f;
  }
  Pose pose(s);
  float lo = pose.world[0].translation.y, hi = lo;
  for (const Transform& t : pose.world) {
    lo = std::min(lo, t.translation.y);
    hi = std::max(hi, t.translation.y);
  }
  float most = 0.0f;
  for (int f = 0; f < clip.frameCount(); ++f) {  // frame by frame: memory for one pose
    poseAtFrame(s, clip, f, pose);
    float a = pose.world[0].translation.y, b = a;
    for (const Transform& t : pose.world) {
      a = std::min(a, t.translation.y);
      b = std::max(b, t.translation.y);
    }
    most = std::max(most, b - a);
  }
  return hi - lo > 1e-9f ? most / (hi - lo) : 0.0f;
}

// What --contacts promises: a hand within 2 cm of its point, a stance foot sliding at most 1 cm.
constexpr float kHandPromiseM = 0.02f, kFootPromiseM = 0.01f;

std::string replaceExtension(const std::string& path, const std::string& ext) {
  const std::size_t slash = path.find_last_of('/'), dot = path.find_last_of('.');
  return (dot == std::string::npos || (slash != std::string::npos && dot < slash) ? path : path.substr(0, dot)) + ext;
}

std::string stemOf(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  const std::string base = slash == std::string::npos ? path : path.substr(slash + 1);
  const std::size_t dot = base.find_last_of('.');
  return dot == std::string::npos || dot == 0 ? base : base.substr(0, dot);
}

const char* sideName(Side s) { return s == Side::kLeft ? "left" : s == Side::kRight ? "right" : "centre"; }

// The options that go together: a glTF target for --name, --replace and --with-scene, an
// action.json source for --with-scene; outputs that are not inputs.
void checkArgs(const RetargetArgs& args, const std::string& format, bool gltfTarget) {
  const RetargetArgs* a = &args;
  if ((!a->name.empty() || !a->replace.empty()) && !gltfTarget) {
    throw std::invalid_argument(std::string(a->name.empty() ? "--replace" : "--name") + ": expected a glTF --to target (the animation goes into it), got '" +
                                a->target + "'");
  }
  if (gltfTarget && format == "bvh") {
    throw std::invalid_argument("-o: expected a .glb or .gltf for the glTF target '" + a->target + "' (its character is written back whole), got '" +
                                a->out + "'");
  }
  if (a->with_scene && (!gltfTarget || !endsWith(a->source, ".json"))) {
    throw std::invalid_argument("--with-scene: expected an action.json source (it has the scene) and a glTF --to target, got '" + a->source +
                                "' onto '" + a->target + "'");
  }
  checkOutputsAreNotInputs("-o", filesWritten(a->out, format), {a->source, a->target, a->map, replaceExtension(a->target, ".bin")});
}

// Writes the retargeted clip: into the glTF character, or as a new .glb/.gltf or BVH.
void writeRetargeted(const RetargetArgs& args, const std::string& format, bool gltfTarget, const std::string& animationName, const Rig& target,
                     const MotionClip& out, const Scene* scene) {
  const RetargetArgs* a = &args;
  try {
    if (gltfTarget) {
      formats::GltfAnimation character;
      character.skeleton = target.skeleton;
      character.joint_nodes = target.joint_nodes;
      formats::CharacterAnimationOptions o;
      o.name = animationName;
      o.replace = !a->replace.empty();
      o.scene = a->with_scene ? scene : nullptr;
      o.metres_per_unit = target.metres_per_unit;
      formats::writeCharacterAnimation(a->target, character, out, a->out, o);
    } else if (format == "glb" || format == "gltf") {
      formats::GltfWriteOptions o;
      o.binary = format == "glb";
      o.generator = std::string("kine ") + KINE_VERSION;
      formats::writeGltf(target.skeleton, out, scene, a->out, o);
    } else if (target.bvh) {
      formats::writeFileAtomically(a->out, formats::writeBvhLike(*target.bvh, target.metres_per_unit, target.skeleton, out));
    } else {
      formats::writeFileAtomically(a->out, formats::writeBvh(target.skeleton, out));
    }
  } catch (const formats::InputError&) {
    throw;  // the character does not take the animation (its name): bad input, nothing written
  } catch (const formats::OutputError&) {
    throw;
  } catch (const std::runtime_error& e) {
    throw OutputError(e.what());
  }
}

// The report: JSON (--json) or lines on stdout.
void printReport(const RetargetArgs& args, bool gltfTarget, const std::string& animationName, const Skeleton& source, const RoleMap& sourceRoles,
                 const Rig& target, const RoleMap& targetRoles, const MotionClip& out, const RetargetReport& report,
                 const std::vector<std::string>& misses) {
  const RetargetArgs* a = &args;
  if (a->json) {
    nlohmann::ordered_json j;
    j["output"] = a->out;
    if (gltfTarget) j["animation"] = animationName;
    j["frames"] = out.frameCount();
    j["root_scale"] = report.root_scale;
    j["root_motion_joint"] = target.skeleton.name(report.motion_joint);
    j["turn_degrees"] = glm::degrees(report.turn_radians);
    nlohmann::ordered_json mapped = nlohmann::ordered_json::array();
    for (int t = 0; t < target.skeleton.jointCount(); ++t) {
      if (!targetRoles.role_of_joint[t]) continue;
      const int sj = sourceRoles.joint(*targetRoles.role_of_joint[t]);
      mapped.push_back({{"target", target.skeleton.name(t)}, {"role", roleName(*targetRoles.role_of_joint[t])},
                        {"source", sj >= 0 ? nlohmann::ordered_json(source.name(sj)) : nlohmann::ordered_json(nullptr)}});
    }
    j["mapped_joints"] = mapped;
    nlohmann::ordered_json cs = nlohmann::ordered_json::array();
    for (const ContactResult& c : report.contacts) {
      cs.push_back({{"kind", c.foot ? "foot" : "hand"}, {"side", sideName(c.side)}, {"first_frame", c.first_frame}, {"last_frame", c.last_frame},
                    {"point_m", {c.point.x, c.point.y, c.point.z}}, {"max_error_m", c.max_error_m},
                    {"promise_m", c.foot ? kFootPromiseM : kHandPromiseM}, {"kept", c.max_error_m <= (c.foot ? kFootPromiseM : kHandPromiseM)}});
    }
    j["contacts"] = cs;
    j["errors"] = misses;
    std::cout << j.dump(2) << "\n";
  } else {
    std::printf("kine retarget: %d target joints mapped by role, root motion on %s scaled by %.3f (leg lengths); wrote %s (%d frames)\n",
                report.mapped_joints, target.skeleton.name(report.motion_joint).c_str(), report.root_scale, a->out.c_str(), out.frameCount());
    if (std::fabs(glm::degrees(report.turn_radians)) >= 0.05f) {
      std::printf("  the source turned %.1f degrees about +Y to face where the target faces (its left x up, at rest)\n",
                  glm::degrees(report.turn_radians));
    }
    if (gltfTarget) {
      std::printf("  the character of %s kept whole, animation '%s' %s\n", a->target.c_str(), animationName.c_str(),
                  a->replace.empty() ? "added" : "replaced");
    }
    if (a->contacts) {
      const bool hand = std::any_of(report.contacts.begin(), report.contacts.end(), [](const kine::ContactResult& c) { return !c.foot; });
      std::printf("  contacts: %d foot stances held, foot slide at most %.4f m", report.stances, report.max_foot_slide_m);
      if (hand) std::printf("; hand on the knob within %.4f m", report.max_hand_error_m);
      std::printf("\n");
    }
  }
}

// kine retarget: the source's motion (an action baked, or a rig's clip) onto the target.
int runRetarget(const RetargetArgs& args) {
  const RetargetArgs* a = &args;
  const std::string format = checkOutputFormat("-o", a->out, "", {"bvh", "glb", "gltf"});
  const bool gltfTarget = endsWith(a->target, ".gltf") || endsWith(a->target, ".glb");
  checkArgs(*a, format, gltfTarget);
  // The source motion.
  Skeleton source = makeBiped();
  MotionClip motion;
  const Scene* scene = nullptr;
  std::unique_ptr<formats::LoadedAction> action;
  ContactOptions contacts;
  if (endsWith(a->source, ".json")) {
    action = std::make_unique<formats::LoadedAction>(formats::loadAction(a->source));
    source = action->task->skeleton();
    learn::BakeReport bake;
    motion = learn::bakeRecorded(*action->task, action->file.recorded, {}, &bake);
    scene = &action->task->world().scene();
    contacts = knobContacts(*action, motion, bake);
  } else {
    RigOptions sourceRig = a->source_rig;
    sourceRig.gltf_units = true;
    Rig r = loadRig(a->source, true, sourceRig);
    printNotes(a->source, r);
    source = std::move(r.skeleton);
    motion = std::move(r.clip);
  }
  std::string animationName = a->replace.empty() ? a->name : a->replace;
  if (animationName.empty() && action) animationName = "open door";
  if (animationName.empty() && (endsWith(a->source, ".gltf") || endsWith(a->source, ".glb"))) {
    // The source animation's own name (--animation by name, or by index, or the first).
    const std::vector<formats::GltfAnimationInfo> list = formats::listGltfAnimations(a->source);
    const std::string& pick = a->source_rig.animation;
    const bool index = !pick.empty() && pick.find_first_not_of("0123456789") == std::string::npos && pick.size() < 9;
    const std::size_t k = index ? static_cast<std::size_t>(std::stoi(pick)) : 0;
    animationName = !pick.empty() && !index ? pick : k < list.size() ? list[k].name : std::string();
  }
  if (animationName.empty()) animationName = stemOf(a->source);
  RigOptions targetRig = a->target_rig;
  targetRig.gltf_units = true;  // measured and moved in metres, written back in its own units
  const Rig target = loadRig(a->target, false, targetRig);
  printNotes(a->target, target);
  const RoleMap sourceRoles = mapRoles(source);
  const RoleMap targetRoles = a->map == "auto" ? mapRoles(target.skeleton) : mapRoles(target.skeleton, readMapping(a->map));
  // Each side's missing roles named with its file: the source's and the target's are told apart.
  try {
    requireBodyRoles(source, sourceRoles);
  } catch (const std::invalid_argument& e) {
    throw formats::InputError(a->source + ": the source " + e.what());
  }
  try {
    requireBodyRoles(target.skeleton, targetRoles);
  } catch (const std::invalid_argument& e) {
    throw formats::InputError(a->target + ": the target " + e.what());
  }
  RetargetReport report;
  RetargetOptions options;
  options.motion_joint = rootMotionJoint(target.skeleton, targetRoles, &target.clip);
  options.contacts = a->contacts ? &contacts : nullptr;
  MotionClip out;
  try {
    out = retargetClip(source, sourceRoles, motion, target.skeleton, targetRoles, options, &report);
  } catch (const std::invalid_argument& e) {
    throw formats::InputError(std::string(e.what()));
  }
  // Refuse rather than write nonsense: the motion must show the target as tall, against its
  // own rest, as it shows the source against the source's (a 1.5 cm character from a scale
  // applied twice is caught here), and two human rigs differ by less than 5 times.
  std::vector<std::string> nonsense;
  const float shownSource = heightInMotion(source, sourceRoles, motion), shownTarget = heightInMotion(target.skeleton, targetRoles, out);
  if (shownSource > 0 && shownTarget > 0 && std::fabs(shownTarget / shownSource - 1.0f) > 0.05f) {
    char buf[300];
    std::snprintf(buf, sizeof buf, "the output shows the target at %.1f%% of its own height where the source shows itself at %.1f%% of its own "
                                   "(more than 5%% apart)", 100.0 * shownTarget, 100.0 * shownSource);
    nonsense.push_back(buf);
  }
  if (!(report.root_scale >= 0.2f && report.root_scale <= 5.0f)) {
    char buf[200];
    std::snprintf(buf, sizeof buf, "a root scale of %.4g between the source's and the target's legs (expected 0.2 to 5 between two human rigs)",
                  report.root_scale);
    nonsense.push_back(buf);
  }
  if (!nonsense.empty() && !a->force) {
    for (const std::string& n : nonsense) std::cerr << "kine retarget: " << n << "\n";
    std::cerr << "kine retarget: nothing written (--force writes it anyway)\n";
    return kExitFailed;
  }
  // The scene turned with the source, to where the target faces.
  Scene turnedScene;
  if (scene && report.turn_radians != 0.0f) {
    turnedScene = placed(*scene, Placement{glm::vec3(0.0f), report.turn_radians});
    scene = &turnedScene;
  }
  writeRetargeted(*a, format, gltfTarget, animationName, target, out, scene);
  // Contacts that missed their promise: the file is written, and the job has failed.
  std::vector<std::string> misses;
  for (const ContactResult& c : report.contacts) {
    const float promise = c.foot ? kFootPromiseM : kHandPromiseM;
    if (c.max_error_m <= promise) continue;
    char buf[200];
    std::snprintf(buf, sizeof buf, "%s %s missed its contact by %.3f m (promise %.2f m) over frames %d-%d", sideName(c.side),
                  c.foot ? "foot" : "hand", c.max_error_m, promise, c.first_frame, c.last_frame);
    misses.push_back(buf);
  }
  printReport(*a, gltfTarget, animationName, source, sourceRoles, target, targetRoles, out, report, misses);
  for (const std::string& m : misses) std::cerr << "kine retarget: " << m << "\n";
  for (const std::string& n : nonsense) std::cerr << "kine retarget: " << n << " (written: --force)\n";
  return misses.empty() && nonsense.empty() ? kExitOk : kExitFailed;
}

}  // namespace

ContactOptions knobContacts(const formats::LoadedAction& action, const MotionClip& baked, const learn::BakeReport& bake) {
  ContactOptions contacts;
  if (bake.touch_frame < 0) return contacts;
  // The hand holds the knob from the touch until the door has swung open.
  const Skeleton& s = action.task->skeleton();
  Pose pose(s);
  poseAtFrame(s, baked, bake.touch_frame, pose);
  // A pulled door's knob moves with the hand that holds it: the contact is the touch alone.
  const bool pulled = action.task->eventHeld();
  contacts.hands.push_back({action.file.options.arm, bake.touch_frame,
                            bake.door_open_frame >= 0 && !pulled ? bake.door_open_frame : bake.touch_frame,
                            pose.world[action.task->arm().end].translation});
  return contacts;
}

// Describes a rig's roles for `kine inspect --roles`.
std::string describeRoles(const Skeleton& s, const RoleMap& roles) {
  std::string out;
  for (int j = 0; j < s.jointCount(); ++j) {
    if (!roles.role_of_joint[j]) continue;
    out += "  " + s.name(j) + " -> " + roleName(*roles.role_of_joint[j]) + (roles.by_shape[j] ? " (by the rig's shape: no name says it)" : roles.by_structure[j] ? " (by structure)" : " (by name)") + "\n";
  }
  out += "  left over:";
  for (std::size_t k = 0; k < roles.left_over.size(); ++k) out += (k ? ", " : " ") + s.name(roles.left_over[k]);
  if (roles.left_over.empty()) out += " none";
  return out + "\n";
}

Runner addRetargetCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("retarget", "Move a learned action (or a BVH motion) onto another skeleton, by joint roles");
  auto a = std::make_shared<RetargetArgs>();
  cmd->add_option("source", a->source, "An action.json from kine learn, or a .bvh")->required();
  cmd->add_option("--to", a->target, "The target skeleton: .bvh, .gltf or .glb")->required();
  cmd->add_option("-o,--out", a->out, "Output .bvh (in the target's own names, offsets, channels and units) or .glb")->required();
  cmd->add_option("--map", a->map, "auto, or a JSON file {\"target joint\": \"role\"} that overrides the names")->capture_default_str();
  cmd->add_flag("--contacts", a->contacts,
                "Keep the hand on the knob (within 2 cm) and the stance feet planted (sliding at most 1 cm) by IK; a miss is exit 1");
  cmd->add_flag("--with-scene", a->with_scene,
                "glTF target and an action.json source: add the door scene (wall, door, knob, its swing) where the action had it");
  cmd->add_flag("--json", a->json, "Print the report as JSON: mapped joints, root scale, contacts in the target's world, errors");
  cmd->add_flag("--force", a->force,
                "Write the output even when it is nonsense: a character more than 5% off its own height, or a root scale outside 0.2 to 5 "
                "(still exit 1)");
  addRigOptions(*cmd, a->target_rig, "", "the target");
  addRigOptions(*cmd, a->source_rig, "source-", "a BVH or glTF source");
  cmd->add_option("--animation", a->source_rig.animation, "glTF source: the animation to retarget, by name or index (default: the first)");
  auto* name = cmd->add_option("--name", a->name,
                               "glTF target: the new animation's name (default: 'open door' for an action, else the source animation's or file's name)");
  auto* replace = cmd->add_option("--replace", a->replace, "glTF target: replace the animation of this name, which must exist, in its place");
  name->excludes(replace);
  return [a]() { return runRetarget(*a); };
}

}  // namespace kine::cli
