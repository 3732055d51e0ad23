#include "formats/action_json.h"

#include <cmath>

namespace kine::formats {

namespace {
double round6(double v) {
  const double r = std::round(v * 1e6) / 1e6;
  return r == 0.0 ? 0.0 : r;
}
double round4(double v) {
  const double r = std::round(v * 1e4) / 1e4;
  return r == 0.0 ? 0.0 : r;
}
double degrees(float radians) { return round4(radians * 180.0 / 3.14159265358979323846); }  // float radians: 1e-4 degrees is what they hold
nlohmann::ordered_json vec(const glm::vec3& v) { return {round6(v.x), round6(v.y), round6(v.z)}; }

nlohmann::ordered_json dofObject(const Skeleton& s, int joint, const float* radians) {
  nlohmann::ordered_json o = nlohmann::ordered_json::object();
  const std::span<const Dof> dofs = s.dofs(joint);
  for (std::size_t k = 0; k < dofs.size(); ++k) o[dofs[k].name] = degrees(radians[k]);
  return o;
}

nlohmann::ordered_json armJoints(const learn::DoorTask& task, int state) {
  const Skeleton& s = task.skeleton();
  float upper[3], middle, hand[3];
  task.armAngles(state, upper, middle, hand);
  nlohmann::ordered_json j;
  j[s.name(task.arm().upper)] = dofObject(s, task.arm().upper, upper);
  j[s.name(task.arm().middle)] = dofObject(s, task.arm().middle, &middle);
  j[s.name(task.arm().end)] = dofObject(s, task.arm().end, hand);
  return j;
}
}  // namespace

nlohmann::ordered_json actionToJson(const ActionRecord& r) {
  const learn::DoorTask& task = *r.task;
  const learn::DoorTaskOptions& to = task.options();
  const learn::TrainingOptions& tr = *r.training;
  const learn::TrainingResult& res = *r.result;
  const BipedOptions& ch = *r.character;
  const DoorSceneOptions& sc = *r.scene;
  const Scene& scene = task.world().scene();

  nlohmann::ordered_json j;
  j["format"] = "kine-action";
  j["version"] = kActionFormatVersion;
  j["control"] = learn::controlName(to.control);
  j["seed"] = tr.seed;
  j["variant"] = r.variant;
  j["solved"] = res.solved;
  j["character"] = {{"type", "biped"},          {"height", round6(ch.height)},     {"root_name", ch.root_name},
                    {"spine_links", ch.spine_links}, {"neck_links", ch.neck_links}, {"fingers", ch.fingers},
                    {"finger_links", ch.finger_links}, {"toes", ch.toes},          {"toe_links", ch.toe_links},
                    {"arm", to.arm == Side::kLeft ? "left" : "right"}};
  const SceneHinge& hinge = scene.hinges[0];
  j["scene"] = {{"type", "door"},
                {"wall_distance", round6(sc.wall_distance)},
                {"wall_thickness", round6(sc.wall_thickness)},
                {"wall_width", round6(sc.wall_width)},
                {"wall_height", round6(sc.wall_height)},
                {"door_size", {round6(sc.door_width), round6(sc.door_height), round6(sc.door_thickness)}},
                {"door_clearance", round6(sc.door_clearance)},
                {"knob", vec(task.knobPosition())},
                {"knob_size", round6(sc.knob_size)},
                {"hinge", {{"pivot", vec(hinge.pivot)}, {"axis", vec(hinge.axis)}}},
                {"hinge_on_left", sc.hinge_on_left},
                {"open_degrees", round6(to.open_degrees)}};
  j["task"] = {{"door_model", learn::doorModelName(to.door)},
               {"step_degrees", round6(to.step_degrees)},
               {"walk_step_cm", round4(to.walk_step_m * 100.0)},
               {"palm_step_cm", round4(to.palm_step_m * 100.0)},
               {"grasp_margin_cm", round4(to.grasp_margin_m * 100.0)},
               {"walk_positions", task.space().dimension(task.walkDimension()).count},
               {"rewards", {{"goal", to.goal_reward}, {"illegal", to.illegal_reward}, {"step", to.step_reward}}}};
  j["learning"] = {{"gamma", round6(tr.gamma)},
                   {"alpha", round6(tr.alpha)},
                   {"epsilon", {{"start", tr.exploration.start}, {"end", tr.exploration.end}, {"decay_epochs", tr.exploration.decay_epochs}}},
                   {"max_epochs", tr.max_epochs},
                   {"step_cap", tr.step_cap},
                   {"random_start_epochs", tr.random_start_epochs >= 0 ? tr.random_start_epochs
                                                                        : (to.control == learn::Control::kFk6 ? 500 : 0)},
                   {"stable_epochs", tr.stable_epochs}};
  nlohmann::ordered_json stats;
  stats["states"] = task.stateCount();
  stats["actions_per_state"] = task.actionCount();
  stats["epochs_to_solution"] = res.solved ? nlohmann::ordered_json(res.epochs_to_solution) : nlohmann::ordered_json(nullptr);
  stats["epochs_run"] = res.epochs_run;
  stats["solution_length"] = res.solved ? nlohmann::ordered_json(res.solution_length) : nlohmann::ordered_json(nullptr);
  stats["shortest_possible"] = r.shortest_length > 0 ? nlohmann::ordered_json(r.shortest_length) : nlohmann::ordered_json(nullptr);
  stats["states_visited"] = res.states_visited;
  j["stats"] = stats;

  // The other arm hangs for the whole action.
  const Skeleton& s = task.skeleton();
  const TwoBoneChain other = armChain(s, to.arm == Side::kLeft ? Side::kRight : Side::kLeft, to.root_name);
  float hanging[3] = {0, 0, 0};
  for (std::size_t k = 0; k < s.dofs(other.upper).size(); ++k) {
    if (s.dofs(other.upper)[k].name == "abduction") hanging[k] = s.dofs(other.upper)[k].min_radians;
  }
  j["fixed_joints"] = {{s.name(other.upper), dofObject(s, other.upper, hanging)}};

  const learn::Solution& sol = res.solution;
  j["start"] = {{"root", vec(task.rootPosition(sol.states.front()))}, {"door", "closed"}, {"joints", armJoints(task, sol.states.front())}};
  nlohmann::ordered_json actions = nlohmann::ordered_json::array();
  for (std::size_t k = 0; k < sol.actions.size(); ++k) {
    const int state = sol.states[k + 1];
    const bool opened = sol.door_open[k + 1] && !sol.door_open[k];
    nlohmann::ordered_json a;
    a["step"] = static_cast<int>(k) + 1;
    a["name"] = task.action(sol.actions[k]).name;
    a["door"] = opened ? "opens" : (sol.door_open[k + 1] ? "open" : "closed");
    a["root"] = vec(task.rootPosition(state));
    a["joints"] = armJoints(task, state);
    actions.push_back(a);
  }
  j["actions"] = actions;
  j["reaches_goal"] = sol.reaches_goal;
  return j;
}

}  // namespace kine::formats
