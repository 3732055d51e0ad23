// `kine export ACTION.json [--format bvh|gltf|glb|ms] -o FILE`: bake the learned action into a
// clip and write it. Without --format, the format is the output's extension. With --character
// (the glTF the action was learned on), the action goes back onto that character: its file
// written whole with the action as one more animation.
#include <cstdio>
#include <iostream>
#include <memory>

#include "formats/action_task.h"
#include "formats/atomic_file.h"
#include "formats/bvh.h"
#include "formats/gltf.h"
#include "formats/gltf_character.h"
#include "formats/input_error.h"
#include "kine/rig/retarget.h"
#include "kine/scene.h"
#include "kine/rig/roles.h"
#include "formats/maxscript.h"
#include "kine/rig/clip_edit.h"
#include "learn/bake.h"
#include "learn/door_scene.h"
#include "tools/commands.h"
#include "tools/output_path.h"
#include "tools/rig_file.h"

namespace kine::cli {

namespace {
struct ExportArgs {
  std::string action, format, out, names = "biped", units = "cm", order = "ZXY", character, name, replace;
  RigOptions rig;
  float fps = 30.0f;
  bool with_scene = false;
};

const std::vector<std::string> kExportFormats = {"bvh", "gltf", "glb", "ms"};

// A motion file that is not an action (by its extension, else its first bytes) is named as
// what it is, not reported as a JSON syntax error: kine convert reads those.
void refuseNonAction(const std::string& path) {
  std::string kind;
  std::string head(16, '\0');
  if (std::FILE* f = std::fopen(path.c_str(), "rb")) {
    head.resize(std::fread(head.data(), 1, head.size(), f));
    std::fclose(f);
  }
  const std::size_t start = head.find_first_not_of(" \t\r\n\xef\xbb\xbf");
  if (endsWith(path, ".bvh") || endsWith(path, ".BVH") || (start != std::string::npos && head.compare(start, 9, "HIERARCHY") == 0)) {
    kind = "a BVH";
  } else if (endsWith(path, ".glb") || endsWith(path, ".GLB") || head.rfind("glTF", 0) == 0) {
    kind = "a GLB";
  } else if (endsWith(path, ".gltf") || endsWith(path, ".GLTF")) {
    kind = "a glTF";
  }
  if (!kind.empty()) throw formats::InputError(path + ": " + kind + "; kine export takes an action.json, use kine convert");
}
}  // namespace

MotionClip inRoom(const formats::LoadedAction& a, const MotionClip& clip) {
  const Placement start = learn::startPlacement(a.file.scene);
  return start.identity() ? clip : placeClip(a.task->skeleton(), clip, start.rotation(), start.position);
}

Scene roomScene(const formats::LoadedAction& a) { return placed(a.task->world().scene(), learn::startPlacement(a.file.scene)); }

std::string exportAction(const formats::LoadedAction& a, const std::string& format, const std::string& out, float fps,
                         const std::string& names, const std::string& units, const std::string& order) {
  learn::BakeOptions bake;
  bake.fps = fps;
  learn::BakeReport report;
  const Skeleton& skeleton = a.task->skeleton();
  const MotionClip clip = inRoom(a, learn::bakeRecorded(*a.task, a.file.recorded, bake, &report));
  const Scene room = roomScene(a);
  if (format == "bvh") {
    formats::BvhWriteOptions o;
    o.names = formats::parseBvhNames(names);
    o.units = formats::parseBvhUnits(units);
    o.rotation_order = order;
    // Streamed to the file; bad options throw before the first byte, and no file is left.
    formats::writeFileAtomically(out, [&](std::ostream& stream) { formats::writeBvh(stream, skeleton, clip, o); });
  } else if (format == "gltf" || format == "glb") {
    formats::GltfWriteOptions o;
    o.binary = format == "glb";
    o.generator = std::string("kine ") + KINE_VERSION;
    formats::writeGltf(skeleton, clip, &room, out, o);
  } else if (format == "ms") {
    formats::MaxScriptOptions o;
    o.mode = formats::MaxScriptMode::kBiped;
    o.biped = a.file.character;
    o.title = std::string("kine ") + learn::controlName(a.file.options.control) + " " + learn::taskKindName(a.task->kind()) + " action";
    formats::writeFileAtomically(out, formats::writeMaxScript(skeleton, clip, &room, o));
  } else {
    throw std::invalid_argument("--format: expected bvh, gltf, glb or ms, got '" + format + "'");
  }
  char buf[256];
  std::snprintf(buf, sizeof buf, "%d frames at %g fps (%.2f s), foot slide %.4f m, %s", report.frames, fps,
                report.duration_seconds, report.max_foot_slide_m,
                report.first_collision_frame < 0 ? "collision-free" : ("COLLISION at frame " + std::to_string(report.first_collision_frame) + ": " + report.first_collision).c_str());
  return buf;
}

namespace {
// The learned action on its Biped, moved by role onto the character's own skeleton and written
// into the character's file.
std::string exportOntoCharacter(const formats::LoadedAction& a, const std::string& characterPath, const RigOptions& rigOptions,
                                const std::string& out, float fps, const formats::CharacterAnimationOptions& options) {
  learn::BakeOptions bake;
  bake.fps = fps;
  learn::BakeReport report;
  const MotionClip clip = learn::bakeRecorded(*a.task, a.file.recorded, bake, &report);
  const Skeleton& biped = a.task->skeleton();
  RigOptions metric = rigOptions;
  metric.gltf_units = true;  // measured and moved in metres, written back in its own units
  const Rig character = loadRig(characterPath, false, metric);
  printNotes(characterPath, character);
  const RoleMap bipedRoles = mapRoles(biped), characterRoles = mapRoles(character.skeleton);
  RetargetOptions ro;
  ro.motion_joint = rootMotionJoint(character.skeleton, characterRoles, &character.clip);
  // With the scene, the character's hand must meet its knob: the contacts are kept by IK.
  const ContactOptions contacts = knobContacts(a, clip, report);
  if (options.scene) ro.contacts = &contacts;
  MotionClip moved;
  RetargetReport retargeted;
  try {
    moved = retargetClip(biped, bipedRoles, clip, character.skeleton, characterRoles, ro, &retargeted);
  } catch (const std::invalid_argument& e) {
    throw formats::InputError(characterPath + ": " + e.what());
  }
  formats::GltfAnimation rig;
  rig.skeleton = character.skeleton;
  rig.joint_nodes = character.joint_nodes;
  formats::CharacterAnimationOptions inUnits = options;
  inUnits.metres_per_unit = character.metres_per_unit;
  // A character facing another way than the Biped: the scene turned with the motion.
  const Scene turned = options.scene && retargeted.turn_radians != 0.0f ? placed(*options.scene, Placement{glm::vec3(0.0f), retargeted.turn_radians})
                                                                        : Scene{};
  if (options.scene && retargeted.turn_radians != 0.0f) inUnits.scene = &turned;
  formats::writeCharacterAnimation(characterPath, rig, moved, out, inUnits);
  char buf[256];
  std::snprintf(buf, sizeof buf, "%d frames at %g fps (%.2f s) onto %s as '%s', %s", report.frames, fps, report.duration_seconds,
                characterPath.c_str(), options.name.c_str(),
                report.first_collision_frame < 0 ? "collision-free" : ("COLLISION at frame " + std::to_string(report.first_collision_frame) + ": " + report.first_collision).c_str());
  return buf;
}
}  // namespace

Runner addExportCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("export", "Bake a learned action.json and write it as BVH, glTF, GLB or MAXScript");
  auto a = std::make_shared<ExportArgs>();
  cmd->add_option("action", a->action, "The action.json that kine learn wrote")->required();
  cmd->add_option("--format", a->format, "bvh, gltf, glb or ms; when not given, the output's extension; when given, the extension must agree");
  cmd->add_option("-o,--out", a->out, "Output file (not the input; a device or FIFO is written through and needs --format)")->required();
  cmd->add_option("--fps", a->fps, "Frames per second, 1 to 1000")->check(numberIn(1, 1000, true, true, "frames per second"))->capture_default_str();
  cmd->add_option("--names", a->names, "BVH joint names: biped (Bip01_L_UpperArm) or cs (Character Studio: Hips, LeftHip, ...)")
      ->capture_default_str();
  cmd->add_option("--units", a->units, "BVH units: cm or m")->capture_default_str();
  cmd->add_option("--rotation-order", a->order, "BVH rotation channel order: ZXY, XYZ, ...")->capture_default_str();
  cmd->add_option("--character", a->character,
                  "The .glb or .gltf the action was learned on (kine learn --character): written back whole with the action added (-o of the same kind)");
  addRigOptions(*cmd, a->rig, "character-", "the --character");
  auto* name = cmd->add_option("--name", a->name, "With --character: the new animation's name (default: 'open door')");
  auto* replace = cmd->add_option("--replace", a->replace, "With --character: replace the animation of this name, which must exist, in its place");
  cmd->add_flag("--with-scene", a->with_scene,
                "With --character: add the door scene (wall, door, knob, its swing) where the action had it, the hand kept on the knob by IK");
  name->excludes(replace);
  return [a]() {
    const std::string format = checkOutputFormat("-o", a->out, a->format, kExportFormats);
    const bool onto = !a->character.empty();
    if (!onto && (!a->name.empty() || !a->replace.empty())) {
      throw std::invalid_argument(std::string(a->name.empty() ? "--replace" : "--name") + ": expected --character with it, got none");
    }
    if (onto) {
      if (!endsWith(a->character, ".glb") && !endsWith(a->character, ".gltf")) {
        throw std::invalid_argument("--character: expected a .glb or .gltf to export onto, got '" + a->character + "'");
      }
      if (format != "glb" && format != "gltf") {
        throw std::invalid_argument("-o: expected a .glb or .gltf for the --character '" + a->character + "', got '" + a->out + "'");
      }
    }
    const std::string characterBin = onto ? a->character.substr(0, a->character.find_last_of('.')) + ".bin" : std::string();
    checkOutputsAreNotInputs("-o", filesWritten(a->out, format), {a->action, a->character, characterBin});
    refuseNonAction(a->action);
    const formats::LoadedAction action = formats::loadAction(a->action);
    formats::CharacterAnimationOptions options;
    options.name = !a->replace.empty() ? a->replace : !a->name.empty() ? a->name : "open door";
    options.replace = !a->replace.empty();
    if (a->with_scene && !onto) throw std::invalid_argument("--with-scene: expected --character with it, got none");
    if (a->with_scene) options.scene = &action.task->world().scene();
    const std::string summary = onto ? exportOntoCharacter(action, a->character, a->rig, a->out, a->fps, options)
                                     : exportAction(action, format, a->out, a->fps, a->names, a->units, a->order);
    std::cout << "kine export: wrote " << a->out << ": " << summary << "\n";
    return summary.find("COLLISION") == std::string::npos ? kExitOk : kExitFailed;
  };
}

}  // namespace kine::cli
