// `kine learn` and `kine demo`.
#include <cstdio>
#include <memory>

#include <iostream>

#include "formats/action_task.h"
#include "formats/atomic_file.h"
#include "formats/scene_json.h"
#include "kine/biped.h"
#include "tools/character_file.h"
#include "tools/commands.h"
#include "tools/learn_run.h"
#include "tools/render_file.h"
#include "tools/view_file.h"
#include "tools/rig_file.h"

namespace kine::cli {

namespace {
struct LearnArgs {
  LearnJob job;
  std::string task = "door";
  std::string table = "auto";
  std::string check = "frames";
  std::string control = "fk";
  std::string door = "external";
  std::string arm = "knob";
  std::string character_file, scene_file;
  RigOptions rig;
  float height = 1.75f;
};
}  // namespace

Runner addLearnCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("learn", "Learn an action by Q-learning: open the door and walk through it, or grab a cup and lift it");
  auto a = std::make_shared<LearnArgs>();
  cmd->add_option("--task", a->task, "Task: door (open the door and walk through it) or grab (take the scene's cup and lift it; try --scene scenes/grab.json)")
      ->capture_default_str();
  cmd->add_option("--control", a->control, "Control: fk, ik or fk6")->capture_default_str();
  cmd->add_option("--arm", a->arm,
                  "Arms: knob (the hand on the knob's side reaches, the other hangs) or both (the door task with fk or fk6: "
                  "both arms are driven and either hand may open the door)")
      ->capture_default_str();
  cmd->add_option("--object", a->job.task.object, "grab: the scene obstacle to take")->capture_default_str();
  cmd->add_option("--lift", a->job.task.lift_m, "grab: how far to lift it, metres (0, 1]")
      ->check(numberIn(0, 1, false, true, "a height in metres"))
      ->capture_default_str();
  cmd->add_option("--character", a->character_file, "The character: a rig (.bvh, .gltf, .glb) measured by joint role, or a Biped JSON {\"height\": 1.6, ...}");
  addRigOptions(*cmd, a->rig, "", "a --character rig");
  cmd->add_option("--height", a->height, "Height in metres to learn on when a --character rig is not a human height (1.0 to 2.3 m)")
      ->check(numberIn(0.5, 3.0, true, true, "a height in metres"))
      ->capture_default_str();
  cmd->add_option("--scene", a->scene_file,
                  "Scene file (kine-scene JSON, docs/scene-file.md): the door and its wall, obstacles as boxes or meshes (grab: the cup among them); default: the paper's scene, scenes/door.json");
  cmd->add_option("--seed", a->job.training.seed, "Random seed, 0 to 2^64-1")->check(unsigned64())->capture_default_str();
  cmd->add_option("--variants", a->job.variants, "Distinct solutions to learn (seed, seed+1, ...), 1 to 1000")
      ->check(integerIn(1, learn::kMaxVariants))
      ->capture_default_str();
  cmd->add_option("--out", a->job.out, "Output folder")->capture_default_str();
  cmd->add_option("--epochs", a->job.training.max_epochs, "Maximum epochs before giving up, 1 to 10^8")
      ->check(integerIn(1, learn::kMaxEpochs))
      ->capture_default_str();
  CLI::Option* doorOption =
      cmd->add_option("--door", a->door, "Door state: external (as in the paper) or markov (a state bit; always, for a door that swings toward the character)")
          ->capture_default_str();
  cmd->add_option("--gamma", a->job.training.gamma, "Discount factor, [0, 1)")
      ->check(numberIn(0, 1, true, false, "a discount factor"))
      ->capture_default_str();
  cmd->add_option("--alpha", a->job.training.alpha, "Learning rate, (0, 1]; 1 is the deterministic update")
      ->check(numberIn(0, 1, false, true, "a learning rate"))
      ->capture_default_str();
  cmd->add_option("--random-starts", a->job.training.random_start_epochs,
                  "Epochs started in random states, 0 to 10^8 (-1: 500 for fk6, 0 otherwise)")
      ->check(integerIn(-1, learn::kMaxEpochs))
      ->capture_default_str();
  cmd->add_option("--table", a->table, "Q table storage: dense, sparse (rows only for the states visited) or auto (sparse above 64 MB); all learn the same")
      ->capture_default_str();
  cmd->add_option("--check", a->check,
                  "What learning checks: frames (every frame the bake plays between two states is clear of the scene, so a solution bakes clean) "
                  "or states (only the states, as the paper did: faster, but a solution whose baked motion collides is then not counted as solved)")
      ->capture_default_str();
  cmd->add_flag("--json", a->job.json, "Print a JSON summary on stdout");
  return [a, doorOption]() {
    if (a->check != "frames" && a->check != "states") throw std::invalid_argument("--check: expected frames or states, got '" + a->check + "'");
    a->job.task.check_frames = a->check == "frames";
    a->job.training.table = learn::parseTableKind(a->table);
    a->job.task.kind = learn::parseTaskKind(a->task);
    a->job.task.control = learn::parseControl(a->control);
    a->job.task.door = learn::parseDoorModel(a->door);
    if (a->arm != "knob" && a->arm != "both") throw std::invalid_argument("--arm: expected knob or both, got '" + a->arm + "'");
    a->job.task.both_arms = a->arm == "both";
    a->job.inputs = {a->character_file, a->scene_file};
    if (!a->character_file.empty()) a->job.character = loadCharacter(a->character_file, a->rig, a->height);
    if (!a->scene_file.empty()) {
      const formats::SceneFile read = formats::readSceneFile(a->scene_file);
      a->job.scene = read.options;
      a->job.grid_given.wall_distance = read.wall_distance_given;
      a->job.scene_file = a->scene_file;
    }
    if (a->job.scene.swing_toward && a->job.task.door == learn::DoorModel::kExternal && doorOption->count() > 0) {
      std::cerr << "kine learn: note: " << a->scene_file
                << " has a door that swings toward the character: its state (closed, held, open) is part of the learning state, as --door markov\n";
    }
    return runLearnJob(a->job);
  };
}

Runner addDemoCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("demo", "Learn the door action on the default Biped and write every format");
  auto job = std::make_shared<LearnJob>();
  job->label = "kine demo";
  cmd->add_option("--out", job->out, "Output folder")->capture_default_str();
  return [job]() {
    const int status = runLearnJob(*job);
    if (status != kExitOk) return status;
    // Every format written so far, from the action file just written (as a user would).
    const formats::LoadedAction action = formats::loadAction(job->out + "/action.json");
    for (const char* format : {"bvh", "glb", "gltf", "ms"}) {
      const std::string path = job->out + "/door." + format;
      const std::string summary = exportAction(action, format, path, 30.0f, "biped", "cm", "ZXY");
      std::cout << "  wrote " << path << ": " << summary << "\n";
    }
    // And a picture of it: the filmstrip.
    const std::string strip = job->out + "/strip.png";
    const RenderResult picture = renderFile(job->out + "/action.json", RenderRequest{});
    formats::writeFileAtomically(strip, picture.bytes);
    std::cout << "  wrote " << strip << ": " << picture.frames << " frames, touch at frame " << picture.touch_frame << "\n";
    // And a page that plays it, opened from disk.
    ViewRequest view;
    view.input = job->out + "/action.json";
    view.out = job->out + "/preview";
    std::cout << "  wrote " << writeViewFolder(view) << "\n";
    return kExitOk;
  };
}

}  // namespace kine::cli
