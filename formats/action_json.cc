#include "formats/action_json.h"

#include <cmath>

#include "formats/detail/json_text.h"
#include "formats/input_error.h"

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
  const BipedProportions& pr = ch.proportions;
  j["character"]["proportions"] = {{"shoulder_height", round6(pr.shoulder_height)}, {"chin_height", round6(pr.chin_height)},
                                   {"hip_height", round6(pr.hip_height)},           {"knee_height", round6(pr.knee_height)},
                                   {"ankle_height", round6(pr.ankle_height)},       {"upper_arm", round6(pr.upper_arm)},
                                   {"forearm", round6(pr.forearm)},                 {"hand", round6(pr.hand)},
                                   {"shoulder_width", round6(pr.shoulder_width)},   {"hip_width", round6(pr.hip_width)},
                                   {"foot_length", round6(pr.foot_length)}};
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

namespace kine::formats {

namespace {

struct Reader {
  std::string path, text;
  [[noreturn]] void fail(const std::string& key, const std::string& expected, const std::string& found) const {
    throw InputError(path + ":" + detail::keyPosition(text, key) + ": expected " + expected + ", found " + found);
  }
  const nlohmann::json& field(const nlohmann::json& o, const std::string& key, const std::string& where) const {
    if (!o.is_object() || !o.contains(key)) fail(where, "a \"" + key + "\" field in \"" + where + "\"", "none");
    return o[key];
  }
  double number(const nlohmann::json& o, const std::string& key, const std::string& where) const {
    const nlohmann::json& v = field(o, key, where);
    if (!v.is_number()) fail(key, "a number for \"" + key + "\"", v.type_name());
    return v.get<double>();
  }
  int integer(const nlohmann::json& o, const std::string& key, const std::string& where) const {
    const nlohmann::json& v = field(o, key, where);
    if (!v.is_number_integer()) fail(key, "an integer for \"" + key + "\"", v.type_name());
    return v.get<int>();
  }
  std::string string(const nlohmann::json& o, const std::string& key, const std::string& where) const {
    const nlohmann::json& v = field(o, key, where);
    if (!v.is_string()) fail(key, "a string for \"" + key + "\"", v.type_name());
    return v.get<std::string>();
  }
  bool boolean(const nlohmann::json& o, const std::string& key, const std::string& where) const {
    const nlohmann::json& v = field(o, key, where);
    if (!v.is_boolean()) fail(key, "true or false for \"" + key + "\"", v.type_name());
    return v.get<bool>();
  }
};

}  // namespace

LoadedAction readActionJson(const std::string& path) {
  Reader r{path, detail::readText(path)};
  const nlohmann::json j = detail::parseJson(r.text, path);
  if (!j.is_object()) throw InputError(path + ":1:1: expected a kine-action JSON object, found " + std::string(j.type_name()));
  if (r.string(j, "format", "format") != "kine-action") r.fail("format", "\"format\": \"kine-action\"", "\"" + j["format"].get<std::string>() + "\"");
  const int version = r.integer(j, "version", "version");
  if (version != kActionFormatVersion) r.fail("version", "version " + std::to_string(kActionFormatVersion), std::to_string(version));

  LoadedAction a;
  const nlohmann::json& ch = r.field(j, "character", "character");
  if (r.string(ch, "type", "character") != "biped") r.fail("type", "a biped character", "\"" + ch["type"].get<std::string>() + "\"");
  a.character.height = static_cast<float>(r.number(ch, "height", "character"));
  a.character.root_name = r.string(ch, "root_name", "character");
  a.character.spine_links = r.integer(ch, "spine_links", "character");
  a.character.neck_links = r.integer(ch, "neck_links", "character");
  a.character.fingers = r.integer(ch, "fingers", "character");
  a.character.finger_links = r.integer(ch, "finger_links", "character");
  a.character.toes = r.integer(ch, "toes", "character");
  a.character.toe_links = r.integer(ch, "toe_links", "character");
  if (ch.contains("proportions")) {
    const nlohmann::json& pj = ch["proportions"];
    BipedProportions& p = a.character.proportions;
    const std::pair<const char*, float*> fields[] = {{"shoulder_height", &p.shoulder_height}, {"chin_height", &p.chin_height},
                                                     {"hip_height", &p.hip_height},           {"knee_height", &p.knee_height},
                                                     {"ankle_height", &p.ankle_height},       {"upper_arm", &p.upper_arm},
                                                     {"forearm", &p.forearm},                 {"hand", &p.hand},
                                                     {"shoulder_width", &p.shoulder_width},   {"hip_width", &p.hip_width},
                                                     {"foot_length", &p.foot_length}};
    for (const auto& [name, field] : fields) *field = static_cast<float>(r.number(pj, name, "proportions"));
  }
  const std::string arm = r.string(ch, "arm", "character");
  if (arm != "left" && arm != "right") r.fail("arm", "\"left\" or \"right\"", "\"" + arm + "\"");

  const nlohmann::json& sc = r.field(j, "scene", "scene");
  if (r.string(sc, "type", "scene") != "door") r.fail("type", "a door scene", "\"" + sc["type"].get<std::string>() + "\"");
  a.scene.wall_distance = static_cast<float>(r.number(sc, "wall_distance", "scene"));
  a.scene.wall_thickness = static_cast<float>(r.number(sc, "wall_thickness", "scene"));
  a.scene.wall_width = static_cast<float>(r.number(sc, "wall_width", "scene"));
  a.scene.wall_height = static_cast<float>(r.number(sc, "wall_height", "scene"));
  const nlohmann::json& size = r.field(sc, "door_size", "scene");
  if (!size.is_array() || size.size() != 3 || !size[0].is_number() || !size[1].is_number() || !size[2].is_number()) {
    r.fail("door_size", "[width, height, thickness]", size.dump());
  }
  a.scene.door_width = size[0].get<float>();
  a.scene.door_height = size[1].get<float>();
  a.scene.door_thickness = size[2].get<float>();
  a.scene.door_clearance = static_cast<float>(r.number(sc, "door_clearance", "scene"));
  a.scene.knob_size = static_cast<float>(r.number(sc, "knob_size", "scene"));
  a.scene.hinge_on_left = r.boolean(sc, "hinge_on_left", "scene");
  const nlohmann::json& knob = r.field(sc, "knob", "scene");
  if (!knob.is_array() || knob.size() != 3 || !knob[1].is_number()) r.fail("knob", "[x, y, z]", knob.dump());
  a.scene.knob_height = knob[1].get<float>();
  // The knob's inset from the free edge follows from its x and the door's width.
  a.scene.knob_inset = 0.5f * a.scene.door_width - std::fabs(knob[0].get<float>());

  const nlohmann::json& t = r.field(j, "task", "task");
  learn::DoorTaskOptions& to = a.task_options;
  try {
    to.control = learn::parseControl(r.string(j, "control", "control"));
    to.door = learn::parseDoorModel(r.string(t, "door_model", "task"));
  } catch (const std::invalid_argument& e) {
    throw InputError(path + ": " + e.what());
  }
  to.arm = arm == "left" ? Side::kLeft : Side::kRight;
  to.root_name = a.character.root_name;
  to.step_degrees = static_cast<float>(r.number(t, "step_degrees", "task"));
  to.walk_step_m = static_cast<float>(r.number(t, "walk_step_cm", "task") / 100.0);
  to.palm_step_m = static_cast<float>(r.number(t, "palm_step_cm", "task") / 100.0);
  to.grasp_margin_m = static_cast<float>(r.number(t, "grasp_margin_cm", "task") / 100.0);
  to.walk_positions = r.integer(t, "walk_positions", "task");
  to.open_degrees = static_cast<float>(r.number(sc, "open_degrees", "scene"));
  a.solved = r.boolean(j, "solved", "solved");
  a.seed = j.contains("seed") && j["seed"].is_number_unsigned() ? j["seed"].get<std::uint64_t>() : 0;
  try {
    a.task = std::make_unique<learn::DoorTask>(makeBiped(a.character), to, a.scene);
  } catch (const std::invalid_argument& e) {
    throw InputError(path + ": " + e.what());
  }

  // Re-simulate the actions by name and check each recorded pose against the simulation.
  const learn::DoorTask& task = *a.task;
  learn::TaskData data(task);
  int state = learn::reset(task, data, task.startState());
  a.solution.states.push_back(state);
  a.solution.door_open.push_back(0);
  const nlohmann::json& actions = r.field(j, "actions", "actions");
  if (!actions.is_array()) r.fail("actions", "an array of actions", actions.type_name());
  std::string names;
  for (int k = 0; k < task.actionCount(); ++k) names += (k ? ", " : "") + task.action(k).name;
  for (std::size_t k = 0; k < actions.size(); ++k) {
    const std::string where = "action " + std::to_string(k + 1);
    const std::string name = r.string(actions[k], "name", "actions");
    int index = -1;
    for (int m = 0; m < task.actionCount(); ++m) {
      if (task.action(m).name == name) index = m;
    }
    if (index < 0) r.fail("\"" + name, "one of the " + std::string(learn::controlName(to.control)) + " actions (" + names + ")", "'" + name + "'");
    const learn::StepResult step = learn::step(task, data, state, index);
    const bool last = k + 1 == actions.size();
    if (step.terminal && step.outcome != learn::Outcome::kGoal) {
      throw InputError(path + ": " + where + " ('" + name + "') is an illegal move for this task (a collision or a forbidden state)");
    }
    if (step.terminal && !last) throw InputError(path + ": " + where + " ('" + name + "') already reaches the goal; expected it last");
    state = step.next;
    a.solution.actions.push_back(index);
    a.solution.states.push_back(state);
    a.solution.door_open.push_back(data.door_open ? 1 : 0);
    if (last) a.solution.reaches_goal = step.outcome == learn::Outcome::kGoal;
    // The recorded root must be where the simulation put it.
    const nlohmann::json& root = r.field(actions[k], "root", "actions");
    const glm::vec3 sim = task.rootPosition(state);
    if (!root.is_array() || root.size() != 3 || std::fabs(root[2].get<double>() - sim.z) > 1e-4) {
      throw InputError(path + ": " + where + " ('" + name + "'): expected the root at z = " + std::to_string(sim.z) +
                       " as the task simulates it, found " + root.dump());
    }
  }
  return a;
}

}  // namespace kine::formats
