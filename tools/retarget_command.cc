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
#include "tools/rig_file.h"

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
  bool contacts = false;
};

}  // namespace

// Describes a rig's roles for `kine inspect --roles`.
std::string describeRoles(const Skeleton& s, const RoleMap& roles) {
  std::string out;
  for (int j = 0; j < s.jointCount(); ++j) {
    if (roles.role_of_joint[j]) out += "  " + s.name(j) + " -> " + roleName(*roles.role_of_joint[j]) + "\n";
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
  cmd->add_flag("--contacts", a->contacts, "Keep the hand on the knob and the stance feet planted by IK");
  return [a]() {
    if (!endsWith(a->out, ".bvh") && !endsWith(a->out, ".glb")) throw std::invalid_argument("-o: expected a .bvh or .glb file, got '" + a->out + "'");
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
        const RoleSide side = action->task_options.arm == Side::kLeft ? RoleSide::kLeft : RoleSide::kRight;
        contacts.hands.push_back({side, bake.touch_frame, bake.door_open_frame >= 0 ? bake.door_open_frame : bake.touch_frame,
                                  pose.world[action->task->arm().end].translation});
      }
    } else {
      Rig r = loadRig(a->source, true);
      source = std::move(r.skeleton);
      motion = std::move(r.clip);
    }
    const Rig target = loadRig(a->target, false);
    const RoleMap sourceRoles = mapRoles(source);
    const RoleMap targetRoles = a->map == "auto" ? mapRoles(target.skeleton) : mapRoles(target.skeleton, readMapping(a->map));
    RetargetReport report;
    const MotionClip out =
        retargetClip(source, sourceRoles, motion, target.skeleton, targetRoles, &report, a->contacts ? &contacts : nullptr);
    try {
      if (endsWith(a->out, ".glb")) {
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
    std::printf("kine retarget: %d target joints mapped by role, root motion scaled by %.3f (hip heights); wrote %s (%d frames)\n",
                report.mapped_joints, report.root_scale, a->out.c_str(), out.frameCount());
    if (a->contacts) {
      std::printf("  contacts: %d foot stances held, foot slide at most %.4f m; hand on the knob within %.4f m\n", report.stances,
                  report.max_foot_slide_m, report.max_hand_error_m);
    }
    return kExitOk;
  };
}

}  // namespace kine::cli
