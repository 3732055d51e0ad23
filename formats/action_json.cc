#include "formats/action_json.h"

#include <cmath>
#include <optional>
#include <sstream>

#include "formats/character_json.h"
#include "formats/detail/scene_json.h"
#include "formats/input_error.h"
#include "formats/json_input.h"
#include "formats/scene_json.h"
#include "kine/rig/biped_names.h"

namespace kine::formats {

float radiansFromDegrees(double degrees) { return static_cast<float>(degrees * 3.14159265358979323846 / 180.0); }

namespace {
double round6(double v) {
  const double r = std::round(v * 1e6) / 1e6;
  return r == 0.0 ? 0.0 : r;
}
double round4(double v) {
  const double r = std::round(v * 1e4) / 1e4;
  return r == 0.0 ? 0.0 : r;
}
constexpr double kPi = 3.14159265358979323846;
// Recorded values are written with the fewest decimals (at least 4 for degrees, 6 for metres)
// that read back to the same float, so that baking the file gives what baking the learned
// solution gives, to the bit: 20 degrees is written 20, an IK angle 37.1593256.
double roundTo(double v, int decimals) {
  const double scale = std::pow(10.0, decimals);
  const double r = std::round(v * scale) / scale;
  return r == 0.0 ? 0.0 : r;
}
double degrees(float radians) {
  const double d = radians * 180.0 / kPi;
  for (int decimals = 4; decimals <= 12; ++decimals) {
    if (radiansFromDegrees(roundTo(d, decimals)) == radians) return roundTo(d, decimals);
  }
  return d;
}
double metres(float m) {
  for (int decimals = 6; decimals <= 12; ++decimals) {
    if (static_cast<float>(roundTo(m, decimals)) == m) return roundTo(m, decimals);
  }
  return m;
}
nlohmann::ordered_json vec(const glm::vec3& v) { return {round6(v.x), round6(v.y), round6(v.z)}; }  // scene positions, as v1 had them
nlohmann::ordered_json exactVec(const glm::vec3& v) { return {metres(v.x), metres(v.y), metres(v.z)}; }

nlohmann::ordered_json dofObject(const Skeleton& s, int joint, const float* radians) {
  nlohmann::ordered_json o = nlohmann::ordered_json::object();
  const std::span<const Dof> dofs = s.dofs(joint);
  for (std::size_t k = 0; k < dofs.size(); ++k) o[dofs[k].name] = degrees(radians[k]);
  return o;
}

// {"joint": {"dof": degrees}}, in the recording's order.
nlohmann::ordered_json jointsJson(const Skeleton& s, const std::vector<learn::JointAngles>& joints) {
  nlohmann::ordered_json j;
  for (const learn::JointAngles& a : joints) j[s.name(a.joint)] = dofObject(s, a.joint, a.radians);
  return j;
}

nlohmann::ordered_json characterJson(const ActionFile& f) {
  const BipedOptions& ch = f.character;
  const learn::TaskOptions& to = f.options;
  nlohmann::ordered_json j = {{"type", "biped"},          {"height", round6(ch.height)},     {"root_name", ch.root_name},
                              {"spine_links", ch.spine_links}, {"neck_links", ch.neck_links}, {"fingers", ch.fingers},
                              {"finger_links", ch.finger_links}, {"toes", ch.toes},          {"toe_links", ch.toe_links},
                              {"arm", to.both_arms ? "both" : to.arm == Side::kLeft ? "left" : "right"}};
  const BipedProportions& pr = ch.proportions;
  j["proportions"] = {{"shoulder_height", round6(pr.shoulder_height)}, {"chin_height", round6(pr.chin_height)},
                      {"hip_height", round6(pr.hip_height)},           {"knee_height", round6(pr.knee_height)},
                      {"ankle_height", round6(pr.ankle_height)},       {"upper_arm", round6(pr.upper_arm)},
                      {"forearm", round6(pr.forearm)},                 {"hand", round6(pr.hand)},
                      {"shoulder_width", round6(pr.shoulder_width)},   {"hip_width", round6(pr.hip_width)},
                      {"foot_length", round6(pr.foot_length)}};
  return j;
}

nlohmann::ordered_json sceneJson(const ActionFile& f) {
  const learn::DoorSceneOptions& sc = f.scene;
  nlohmann::ordered_json j = {{"type", "door"},
                              {"wall_distance", round6(sc.wall_distance)},
                              {"wall_thickness", round6(sc.wall_thickness)},
                              {"wall_width", round6(sc.wall_width)},
                              {"wall_height", round6(sc.wall_height)},
                              {"door_size", {round6(sc.door_width), round6(sc.door_height), round6(sc.door_thickness)}},
                              {"door_clearance", round6(sc.door_clearance)},
                              {"knob", vec(f.knob)},
                              {"knob_size", round6(sc.knob_size)},
                              {"hinge", {{"pivot", vec(f.hinge_pivot)}, {"axis", vec(f.hinge_axis)}}},
                              {"hinge_on_left", sc.hinge_on_left},
                              {"open_degrees", round6(f.options.open_degrees)}};
  // Written only where they differ from the defaults, so files without them stay as they were.
  if (sc.max_open_degrees != learn::DoorSceneOptions{}.max_open_degrees) j["max_open_degrees"] = round6(sc.max_open_degrees);
  if (sc.swing_toward) j["swing"] = "toward";
  if (!sc.obstacles.empty()) j["obstacles"] = sceneToJson(sc)["obstacles"];
  if (sc.goal) j["goal"] = sceneToJson(sc)["goal"];
  if (!learn::startPlacement(sc).identity()) j["start"] = sceneToJson(sc)["start"];
  if (!sc.walls.empty()) j["walls"] = sceneToJson(sc)["walls"];
  return j;
}

nlohmann::ordered_json taskJson(const ActionFile& f) {
  const learn::TaskOptions& to = f.options;
  nlohmann::ordered_json j = {{"door_model", learn::doorModelName(to.door)},
                              {"step_degrees", round6(to.step_degrees)},
                              {"walk_step_cm", round4(to.walk_step_m * 100.0)},
                              {"palm_step_cm", round4(to.palm_step_m * 100.0)},
                              {"grasp_margin_cm", round4(to.grasp_margin_m * 100.0)},
                              {"walk_positions", to.walk_positions},
                              {"rewards", {{"goal", to.goal_reward}, {"illegal", to.illegal_reward}, {"step", to.step_reward}}}};
  // Written only where the route reaches further than the paper's 3 positions ahead.
  if (to.walk_ahead != 3) j["walk_ahead"] = to.walk_ahead;
  // Written only where the IK palm grid is not the paper's 16 a side (it follows the body).
  if (to.palm_grid != learn::TaskOptions{}.palm_grid) j["palm_grid"] = to.palm_grid;
  // The grab task's; door files stay as they were.
  if (to.kind == learn::TaskKind::kGrab) {
    j["type"] = "grab";
    j["object"] = to.object;
    j["lift_cm"] = round4(to.lift_m * 100.0);
  }
  return j;
}

nlohmann::ordered_json orNull(int v, bool given) { return given ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr); }

nlohmann::ordered_json statsJson(const ActionStats& st) {
  nlohmann::ordered_json j;
  j["states"] = st.states;
  j["actions_per_state"] = st.actions_per_state;
  j["epochs_to_solution"] = orNull(st.epochs_to_solution, st.epochs_to_solution >= 0);
  j["epochs_run"] = st.epochs_run;
  j["solution_length"] = orNull(st.solution_length, st.solution_length >= 0);
  j["shortest_possible"] = orNull(st.shortest_possible, st.shortest_possible > 0);
  j["states_visited"] = st.states_visited;
  return j;
}

// The start and each action: the event's word, (grab) where the object is, the root, the joints.
void posesJson(const ActionFile& f, const Skeleton& s, nlohmann::ordered_json& j) {
  const learn::RecordedAction& r = f.recorded;
  const std::vector<learn::RecordedPose>& poses = r.poses;
  j["start"] = {{"root", exactVec(poses.front().root)}};
  j["start"][f.event_field] = f.event_words.front();
  if (poses.front().has_object) j["start"]["object"] = exactVec(poses.front().object);
  j["start"]["joints"] = jointsJson(s, poses.front().joints);
  nlohmann::ordered_json actions = nlohmann::ordered_json::array();
  for (std::size_t k = 0; k < r.actions.size(); ++k) {
    const learn::RecordedPose& p = poses[k + 1];
    nlohmann::ordered_json a;
    a["step"] = static_cast<int>(k) + 1;
    a["name"] = f.action_names[k];
    a[f.event_field] = f.event_words[k + 1];
    if (p.has_object) a["object"] = exactVec(p.object);
    a["root"] = exactVec(p.root);
    a["joints"] = jointsJson(s, p.joints);
    actions.push_back(a);
  }
  j["actions"] = actions;
}
}  // namespace

ActionFile actionFileOf(const learn::Task& task, const BipedOptions& character, const learn::DoorSceneOptions& scene,
                        const learn::TrainingOptions& training, const learn::TrainingResult& result, int variant, int shortest_length) {
  ActionFile f;
  f.options = task.options();
  f.options.walk_positions = task.space().dimension(task.walkDimension()).count;
  f.character = character;
  f.scene = scene;
  const Scene& built = task.world().scene();
  f.knob = built.objects[built.findObject("knob")].box.center;
  f.hinge_pivot = built.hinges[0].pivot;
  f.hinge_axis = built.hinges[0].axis;
  f.learning.seed = training.seed;
  f.learning.gamma = training.gamma;
  f.learning.alpha = training.alpha;
  f.learning.exploration = training.exploration;
  f.learning.max_epochs = training.max_epochs;
  f.learning.step_cap = training.step_cap;
  f.learning.random_start_epochs = learn::resolved(training, f.options.control).random_start_epochs;
  f.learning.stable_epochs = training.stable_epochs;
  f.stats.states = task.stateCount();
  f.stats.actions_per_state = task.actionCount();
  f.stats.epochs_to_solution = result.solved ? result.epochs_to_solution : -1;
  f.stats.epochs_run = result.epochs_run;
  f.stats.solution_length = result.solved ? result.solution_length : -1;
  f.stats.shortest_possible = shortest_length;
  f.stats.states_visited = result.states_visited;
  f.variant = variant;
  f.solved = result.solved;
  f.recorded = learn::recordSolution(task, result.solution);
  for (int a : f.recorded.actions) f.action_names.push_back(task.action(a).name);
  f.event_field = task.eventField();
  const std::vector<learn::RecordedPose>& poses = f.recorded.poses;
  f.event_words.push_back(task.eventWord(learn::EventStage::kBefore, learn::EventStage::kBefore, true));
  for (std::size_t k = 1; k < poses.size(); ++k) {
    f.event_words.push_back(task.eventWord(learn::eventStage(poses[k - 1]), learn::eventStage(poses[k]), false));
  }
  return f;
}

nlohmann::ordered_json actionToJson(const ActionFile& f) {
  const learn::TaskOptions& to = f.options;
  const ActionLearning& l = f.learning;
  nlohmann::ordered_json j;
  j["format"] = "kine-action";
  j["version"] = kActionFormatVersion;
  j["control"] = learn::controlName(to.control);
  j["seed"] = l.seed;
  j["variant"] = f.variant;
  j["solved"] = f.solved;
  j["character"] = characterJson(f);
  j["scene"] = sceneJson(f);
  j["task"] = taskJson(f);
  j["learning"] = {{"gamma", round6(l.gamma)},
                   {"alpha", round6(l.alpha)},
                   {"epsilon", {{"start", l.exploration.start}, {"end", l.exploration.end}, {"decay_epochs", l.exploration.decay_epochs}}},
                   {"max_epochs", l.max_epochs},
                   {"step_cap", l.step_cap},
                   {"random_start_epochs", l.random_start_epochs},
                   {"stable_epochs", l.stable_epochs}};
  j["stats"] = statsJson(f.stats);
  // The other arm hangs for the whole action.
  const Skeleton s = makeBiped(f.character);
  if (!f.recorded.fixed.empty()) j["fixed_joints"] = jointsJson(s, f.recorded.fixed);
  posesJson(f, s, j);
  j["reaches_goal"] = f.recorded.reaches_goal;
  return j;
}

}  // namespace kine::formats
