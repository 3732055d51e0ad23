// `kine retarget SOURCE --to TARGET -o OUT.bvh|.glb [--map FILE]`: move a learned action (or a
// BVH motion) onto another skeleton, mapping joints by role.
#include <cstdio>
#include <iostream>
#include <memory>

#include "formats/action_json.h"
#include "formats/atomic_file.h"
#include "formats/bvh.h"
#include "formats/detail/json_text.h"
#include "formats/gltf.h"
#include "formats/input_error.h"
#include "kine/biped.h"
#include "kine/retarget.h"
#include "learn/bake.h"
#include "tools/commands.h"
#include "tools/output_path.h"
#include "tools/rig_file.h"

#include <nlohmann/json.hpp>

namespace kine::cli {

namespace {

std::vector<std::pair<std::string, std::string>> readMapping(const std::string& path) {
  const std::string text = formats::detail::readText(path);
  const nlohmann::json j = formats::detail::parseJson(text, path);
  if (!j.is_object()) throw formats::InputError(path + ":1:1: expected an object {\"joint name\": \"role\"}, found " + std::string(j.type_name()));
  std::vector<std::pair<std::string, std::string>> out;
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (!it.value().is_string()) {
      throw formats::InputError(path + ":" + formats::detail::keyPosition(text, it.key()) + ": expected a role name for '" + it.key() +
                                "', found " + it.value().type_name());
    }
    out.emplace_back(it.key(), it.value().get<std::string>());
  }
  return out;
}

struct RetargetArgs {
  std::string source, target, out, map = "auto";
  bool contacts = false, json = false;
  RigOptions target_rig, source_rig;
};

// What --contacts promises: a hand within 2 cm of its point, a stance foot sliding at most 1 cm.
constexpr float kHandPromiseM = 0.02f, kFootPromiseM = 0.01f;

const char* sideName(Side s) { return s == Side::kLeft ? "left" : s == Side::kRight ? "right" : "centre"; }

}  // namespace

// Describes a rig's roles for `kine inspect --roles`.
std::string describeRoles(const Skeleton& s, const RoleMap& roles) {
  std::string out;
  for (int j = 0; j < s.jointCount(); ++j) {
    if (!roles.role_of_joint[j]) continue;
    out += "  " + s.name(j) + " -> " + roleName(*roles.role_of_joint[j]) + (roles.by_structure[j] ? " (by structure)" : " (by name)") + "\n";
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
  cmd->add_flag("--json", a->json, "Print the report as JSON: mapped joints, root scale, contacts in the target's world, errors");
  addRigOptions(*cmd, a->target_rig, "", "the target");
  addRigOptions(*cmd, a->source_rig, "source-", "a BVH or glTF source");
  return [a]() {
    const std::string format = checkOutputFormat("-o", a->out, "", {"bvh", "glb"});
    checkOutputsAreNotInputs("-o", {a->out}, {a->source, a->target, a->map});
    // The source motion.
    Skeleton source = makeBiped();
    MotionClip motion;
    const Scene* scene = nullptr;
    std::unique_ptr<formats::LoadedAction> action;
    ContactOptions contacts;
    if (endsWith(a->source, ".json")) {
      action = std::make_unique<formats::LoadedAction>(formats::readActionJson(a->source));
      source = action->task->skeleton();
      learn::BakeReport bake;
      motion = learn::bakeSolution(*action->task, action->solution, {}, &bake);
      scene = &action->task->world().scene();
      if (bake.touch_frame >= 0) {
        // The hand holds the knob from the touch until the door has swung open.
        Pose pose(source);
        poseAtFrame(source, motion, bake.touch_frame, pose);
        const Side side = action->task_options.arm;
        contacts.hands.push_back({side, bake.touch_frame, bake.door_open_frame >= 0 ? bake.door_open_frame : bake.touch_frame,
                                  pose.world[action->task->arm().end].translation});
      }
    } else {
      Rig r = loadRig(a->source, true, a->source_rig);
      printNotes(a->source, r);
      source = std::move(r.skeleton);
      motion = std::move(r.clip);
    }
    const Rig target = loadRig(a->target, false, a->target_rig);
    printNotes(a->target, target);
    const RoleMap sourceRoles = mapRoles(source);
    const RoleMap targetRoles = a->map == "auto" ? mapRoles(target.skeleton) : mapRoles(target.skeleton, readMapping(a->map));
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
    try {
      if (format == "glb") {
        formats::GltfWriteOptions o;
        o.binary = true;
        o.generator = std::string("kine ") + KINE_VERSION;
        formats::writeGltf(target.skeleton, out, scene, a->out, o);
      } else if (target.bvh) {
        formats::writeFileAtomically(a->out, formats::writeBvhLike(*target.bvh, target.metres_per_unit, target.skeleton, out));
      } else {
        formats::writeFileAtomically(a->out, formats::writeBvh(target.skeleton, out));
      }
    } catch (const std::runtime_error& e) {
      throw OutputError(e.what());
    }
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
    if (a->json) {
      nlohmann::ordered_json j;
      j["output"] = a->out;
      j["frames"] = out.frameCount();
      j["root_scale"] = report.root_scale;
      j["root_motion_joint"] = target.skeleton.name(report.motion_joint);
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
      if (a->contacts) {
        std::printf("  contacts: %d foot stances held, foot slide at most %.4f m; hand on the knob within %.4f m\n", report.stances,
                    report.max_foot_slide_m, report.max_hand_error_m);
      }
    }
    for (const std::string& m : misses) std::cerr << "kine retarget: " << m << "\n";
    return misses.empty() ? kExitOk : kExitFailed;
  };
}

}  // namespace kine::cli
