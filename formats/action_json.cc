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
double degrees4(float radians) { return round4(radians * 180.0 / 3.14159265358979323846); }  // version 1's rounding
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

nlohmann::ordered_json armJoints(const learn::Task& task, learn::StateIndex state) {
  const Skeleton& s = task.skeleton();
  float upper[3], middle, hand[3];
  task.armAngles(state, upper, middle, hand);
  nlohmann::ordered_json j;
  j[s.name(task.arm().upper)] = dofObject(s, task.arm().upper, upper);
  j[s.name(task.arm().middle)] = dofObject(s, task.arm().middle, &middle);
  j[s.name(task.arm().end)] = dofObject(s, task.arm().end, hand);
  if (task.options().both_arms) {  // the other arm's too; one-arm files stay as they were
    task.otherArmAngles(state, upper, middle, hand);
    j[s.name(task.otherArm().upper)] = dofObject(s, task.otherArm().upper, upper);
    j[s.name(task.otherArm().middle)] = dofObject(s, task.otherArm().middle, &middle);
    j[s.name(task.otherArm().end)] = dofObject(s, task.otherArm().end, hand);
  }
  return j;
}
}  // namespace

nlohmann::ordered_json actionToJson(const ActionRecord& r) {
  const learn::Task& task = *r.task;
  const learn::TaskOptions& to = task.options();
  const learn::DoorTask* door = dynamic_cast<const learn::DoorTask*>(&task);
  const learn::GrabTask* grab = dynamic_cast<const learn::GrabTask*>(&task);
  const learn::TrainingOptions& tr = *r.training;
  const learn::TrainingResult& res = *r.result;
  const BipedOptions& ch = *r.character;
  const learn::DoorSceneOptions& sc = *r.scene;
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
                    {"arm", to.both_arms ? "both" : to.arm == Side::kLeft ? "left" : "right"}};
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
                {"knob", vec(scene.objects[scene.findObject("knob")].box.center)},
                {"knob_size", round6(sc.knob_size)},
                {"hinge", {{"pivot", vec(hinge.pivot)}, {"axis", vec(hinge.axis)}}},
                {"hinge_on_left", sc.hinge_on_left},
                {"open_degrees", round6(to.open_degrees)}};
  // Written only where they differ from the defaults, so files without them stay as they were.
  if (sc.max_open_degrees != learn::DoorSceneOptions{}.max_open_degrees) j["scene"]["max_open_degrees"] = round6(sc.max_open_degrees);
  if (sc.swing_toward) j["scene"]["swing"] = "toward";
  if (!sc.obstacles.empty()) j["scene"]["obstacles"] = sceneToJson(sc)["obstacles"];
  if (sc.goal) j["scene"]["goal"] = sceneToJson(sc)["goal"];
  if (!learn::startPlacement(sc).identity()) j["scene"]["start"] = sceneToJson(sc)["start"];
  if (!sc.walls.empty()) j["scene"]["walls"] = sceneToJson(sc)["walls"];
  j["task"] = {{"door_model", learn::doorModelName(to.door)},
               {"step_degrees", round6(to.step_degrees)},
               {"walk_step_cm", round4(to.walk_step_m * 100.0)},
               {"palm_step_cm", round4(to.palm_step_m * 100.0)},
               {"grasp_margin_cm", round4(to.grasp_margin_m * 100.0)},
               {"walk_positions", task.space().dimension(task.walkDimension()).count},
               {"rewards", {{"goal", to.goal_reward}, {"illegal", to.illegal_reward}, {"step", to.step_reward}}}};
  // Written only where the route reaches further than the paper's 3 positions ahead.
  if (to.walk_ahead != 3) j["task"]["walk_ahead"] = to.walk_ahead;
  // Written only where the IK palm grid is not the paper's 16 a side (it follows the body).
  if (to.palm_grid != learn::TaskOptions{}.palm_grid) j["task"]["palm_grid"] = to.palm_grid;
  // The grab task's; door files stay as they were.
  if (grab) {
    j["task"]["type"] = "grab";
    j["task"]["object"] = to.object;
    j["task"]["lift_cm"] = round4(to.lift_m * 100.0);
  }
  j["learning"] = {{"gamma", round6(tr.gamma)},
                   {"alpha", round6(tr.alpha)},
                   {"epsilon", {{"start", tr.exploration.start}, {"end", tr.exploration.end}, {"decay_epochs", tr.exploration.decay_epochs}}},
                   {"max_epochs", tr.max_epochs},
                   {"step_cap", tr.step_cap},
                   {"random_start_epochs", learn::resolved(tr, to.control).random_start_epochs},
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
  if (!to.both_arms) j["fixed_joints"] = {{s.name(other.upper), dofObject(s, other.upper, hanging)}};

  const learn::Solution& sol = res.solution;
  // Grab: where the object is at each step (where it stands until the hand closes on it).
  std::optional<learn::TaskData> data;
  if (grab) data.emplace(task);
  auto objectAt = [&](learn::StateIndex state, bool held) { return exactVec(grab->objectAt(*data, state, held)); };
  j["start"] = {{"root", exactVec(task.rootPosition(sol.states.front()))}};
  if (door) j["start"]["door"] = "closed";
  if (grab) {
    j["start"]["hand"] = "open";
    j["start"]["object"] = objectAt(sol.states.front(), false);
  }
  j["start"]["joints"] = armJoints(task, sol.states.front());
  nlohmann::ordered_json actions = nlohmann::ordered_json::array();
  for (std::size_t k = 0; k < sol.actions.size(); ++k) {
    const learn::StateIndex state = sol.states[k + 1];
    const bool happened = sol.event[k + 1] && !sol.event[k];
    nlohmann::ordered_json a;
    a["step"] = static_cast<int>(k) + 1;
    a["name"] = task.action(sol.actions[k]).name;
    if (door && door->pulled()) {
      // Pulled open: "opens" (unlatched and taken hold of), "held", "swings open" (let go of), "open".
      const int was = door->doorLevel(sol.states[k]), is = door->doorLevel(state);
      a["door"] = is == 0 ? "closed" : is == 1 ? (was == 0 ? "opens" : "held") : was < 2 ? "swings open" : "open";
    } else if (door) {
      a["door"] = happened ? "opens" : (sol.event[k + 1] ? "open" : "closed");
    }
    if (grab) {
      a["hand"] = happened ? "closes" : (sol.event[k + 1] ? "holding" : "open");
      a["object"] = objectAt(state, sol.event[k + 1] != 0);
    }
    a["root"] = exactVec(task.rootPosition(state));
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

std::string quoted(const std::string& s) { return describeJson(s); }
std::string number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

double degreesOf(float radians) { return degrees4(radians); }  // as version 1 wrote them and as messages show limits

// Recorded values are rounded to 1e-4 degrees and 1e-6 metres; what is further off was not
// written by this task.
constexpr double kDegreesTolerance = 1e-3;
constexpr double kMetresTolerance = 1e-4;

// A recorded pose, {"joint": {"dof": degrees}}: every joint is the Biped's, every DOF is the
// joint's, and every value lies within the DOF's limits.
void checkLimits(const Skeleton& s, const JsonNode& joints, const std::string& context) {
  joints.expectObject("an object of joints and their degrees of freedom");
  for (const std::string& name : joints.keys()) {
    const JsonNode joint = joints[name];
    const int j = s.find(name);
    if (j < 0) throw InputError(joint.keyWhere() + ": expected a joint of this Biped (" + context + "), found " + quoted(name));
    joint.expectObject("an object of degrees of freedom in degrees");
    const std::span<const Dof> dofs = s.dofs(j);
    std::string names;
    for (const Dof& d : dofs) names += (names.empty() ? "" : ", ") + d.name;
    for (const std::string& dofName : joint.keys()) {
      const JsonNode value = joint[dofName];
      const Dof* dof = nullptr;
      for (const Dof& d : dofs) {
        if (d.name == dofName) dof = &d;
      }
      if (dof == nullptr) {
        throw InputError(value.keyWhere() + ": expected a degree of freedom of " + name + " (" + (names.empty() ? "none" : names) + ") (" +
                         context + "), found " + quoted(dofName));
      }
      const double lo = degreesOf(dof->min_radians), hi = degreesOf(dof->max_radians);
      if (!value.json().is_number()) value.fail("a number of degrees", value.describe());
      const double v = value.json().get<double>();
      if (!(v >= lo - kDegreesTolerance && v <= hi + kDegreesTolerance)) {
        value.failPlain(name + " " + dofName + " within its limits, " + number(lo) + " to " + number(hi) + " degrees (" + context + ")",
                        value.describe());
      }
    }
  }
}

// The acting arm's recorded angles are the ones the task simulates for the state.
void checkArm(const learn::Task& task, learn::StateIndex state, const JsonNode& joints, const std::string& context) {
  const Skeleton& s = task.skeleton();
  float upper[3], middle, hand[3];
  task.armAngles(state, upper, middle, hand);
  const std::pair<int, const float*> arm[] = {{task.arm().upper, upper}, {task.arm().middle, &middle}, {task.arm().end, hand}};
  for (const auto& [joint, radians] : arm) {
    const JsonNode recorded = joints[s.name(joint)];
    const std::span<const Dof> dofs = s.dofs(joint);
    for (std::size_t k = 0; k < dofs.size(); ++k) {
      const JsonNode value = recorded[dofs[k].name];
      const double simulated = degreesOf(radians[k]);
      if (std::fabs(value.json().get<double>() - simulated) > kDegreesTolerance) {
        value.failPlain(s.name(joint) + " " + dofs[k].name + " at " + number(simulated) + " degrees as the task simulates it (" + context + ")",
                        value.describe());
      }
    }
  }
}

void checkRoot(const JsonNode& root, const glm::vec3& simulated, const std::string& context) {
  root.expectArray("[x, y, z] in metres", 3);
  for (std::size_t k = 0; k < 3; ++k) {
    if (std::fabs(root[k].real() - simulated[static_cast<int>(k)]) > kMetresTolerance) {
      root.failPlain("the root at [" + number(simulated.x) + ", " + number(simulated.y) + ", " + number(simulated.z) +
                         "] as the task simulates it (" + context + ")",
                     root.describe());
    }
  }
}

// The index of the action an action entry names, one of the task's (else the entry's error).
int actionNamed(const learn::Task& task, const JsonNode& nameNode) {
  const std::string name = nameNode.string();
  for (int m = 0; m < task.actionCount(); ++m) {
    if (task.action(m).name == name) return m;
  }
  std::string names;
  for (int k = 0; k < task.actionCount(); ++k) names += (k ? ", " : "") + task.action(k).name;
  nameNode.fail("one of the " + std::string(learn::controlName(task.options().control)) + " actions (" + names + ")", nameNode.describe());
}

// Version 1 recorded its angles rounded to 1e-4 degrees: the actions are re-simulated by name
// and each recorded pose checked against the simulation, and the poses baked are the
// simulation's (so a version-1 file exports as it always did).
void readVersion1(const JsonNode& j, const learn::Task& task, LoadedAction& a) {
  const learn::TaskOptions& to = a.task_options;
  // Recorded poses: within the joints' limits, and the acting arm where the simulation puts it.
  const Skeleton& skeleton = task.skeleton();
  if (const std::optional<JsonNode> fixed = j.find("fixed_joints")) checkLimits(skeleton, *fixed, "in fixed_joints");
  learn::TaskData data(task);
  learn::Solution solution;
  learn::StateIndex state = learn::reset(task, data, task.startState());
  if (const std::optional<JsonNode> start = j.find("start")) {
    start->expectObject("an object with the start pose");
    checkLimits(skeleton, (*start)["joints"], "at the start");
    checkArm(task, state, (*start)["joints"], "at the start");
    checkRoot((*start)["root"], task.rootPosition(state), "at the start");
  }

  // Re-simulate the actions by name and check each recorded pose against the simulation.
  solution.states.push_back(state);
  solution.event.push_back(0);
  const JsonNode actions = j["actions"];
  actions.expectArray("an array of actions");
  for (std::size_t k = 0; k < actions.size(); ++k) {
    const JsonNode action = actions[k];
    action.expectObject("an object {\"name\", \"root\", \"joints\", ...}");
    const JsonNode nameNode = action["name"];
    const std::string name = nameNode.string();
    const int index = actionNamed(task, nameNode);
    const std::string context = "action " + std::to_string(k + 1) + ", '" + name + "'";
    const learn::StepResult step = learn::step(task, data, state, index);
    const bool last = k + 1 == actions.size();
    if (step.terminal && step.outcome != learn::Outcome::kGoal) {
      nameNode.failPlain("a legal move (" + context + ")", "a collision or a forbidden state");
    }
    if (step.terminal && !last) nameNode.failPlain("the move that reaches the goal last (" + context + ")", "more actions after it");
    state = step.next;
    solution.actions.push_back(index);
    solution.states.push_back(state);
    solution.event.push_back(data.event ? 1 : 0);
    if (last) solution.reaches_goal = step.outcome == learn::Outcome::kGoal;
    checkLimits(skeleton, action["joints"], "in " + context);
    checkArm(task, state, action["joints"], "in " + context);
    checkRoot(action["root"], task.rootPosition(state), "in " + context);
    if (const auto* grab = dynamic_cast<const learn::GrabTask*>(&task)) {
      // The hand and the cup where the simulation has them.
      const JsonNode hand = action["hand"];
      const std::string expected = step.event ? "closes" : data.event ? "holding" : "open";
      if (hand.string() != expected) hand.failPlain("\"" + expected + "\" as the task simulates it (" + context + ")", hand.describe());
      const glm::vec3 at = grab->objectAt(data, state, data.event);
      const JsonNode object = action["object"];
      object.expectArray("[x, y, z] in metres", 3);
      for (std::size_t c = 0; c < 3; ++c) {
        if (std::fabs(object[c].real() - at[static_cast<int>(c)]) > kMetresTolerance) {
          object.failPlain("the " + to.object + " at [" + number(at.x) + ", " + number(at.y) + ", " + number(at.z) + "] as the task simulates it (" +
                               context + ")",
                           object.describe());
        }
      }
    }
  }
  a.recorded = learn::recordSolution(task, solution);
}

// A recorded joint set, {"joint": {"dof": degrees}}: within the limits (checkLimits), every DOF
// of each joint given.
std::vector<learn::JointAngles> jointsOf(const Skeleton& s, const JsonNode& joints, const std::string& context) {
  checkLimits(s, joints, context);
  std::vector<learn::JointAngles> out;
  for (const std::string& name : joints.keys()) {
    const JsonNode joint = joints[name];
    learn::JointAngles ja;
    ja.joint = s.find(name);
    const std::span<const Dof> dofs = s.dofs(ja.joint);
    if (dofs.size() > 3) joint.failPlain("a joint of at most 3 degrees of freedom (" + context + ")", quoted(name));
    ja.count = static_cast<int>(dofs.size());
    for (int k = 0; k < ja.count; ++k) ja.radians[k] = radiansFromDegrees(joint[dofs[k].name].json().get<double>());
    out.push_back(ja);
  }
  return out;
}

glm::vec3 pointOf(const JsonNode& node) {
  node.expectArray("[x, y, z] in metres", 3);
  return {node[0].real(-1000, 1000, "metres"), node[1].real(-1000, 1000, "metres"), node[2].real(-1000, 1000, "metres")};
}

// Version 2 records each pose exactly: it is read as it stands, nothing re-simulated (that is
// kine inspect --verify, learn::verifyRecorded).
void readRecorded(const JsonNode& j, const learn::Task& task, LoadedAction& a) {
  const Skeleton& skeleton = task.skeleton();
  const bool grab = task.kind() == learn::TaskKind::kGrab;
  learn::RecordedAction& r = a.recorded;
  if (const std::optional<JsonNode> fixed = j.find("fixed_joints")) r.fixed = jointsOf(skeleton, *fixed, "in fixed_joints");
  // The event as a step records it: the door "closed", "opens" (this action unlatches it) or
  // "open"; the hand "open", "closes" or "holding".
  const std::string field = grab ? "hand" : "door";
  const char* before = grab ? "open" : "closed";
  const char* happens = grab ? "closes" : "opens";
  const char* after = grab ? "holding" : "open";
  const auto* doorTask = dynamic_cast<const learn::DoorTask*>(&task);
  const bool pulled = doorTask && doorTask->pulled();
  int level = 0;  // a pulled door's: 0 closed, 1 held, 2 open
  auto eventOf = [&](const JsonNode& step, bool previous, bool start, const std::string& context) {
    const JsonNode node = step[field];
    const std::string v = node.string();
    if (pulled && !start) {
      // "opens" and "swings open" where the door's state changes, "closed", "held", "open" where it stays.
      const char* expected = level == 0 ? "\"closed\", \"opens\" or \"swings open\"" : level == 1 ? "\"held\" or \"swings open\"" : "\"open\"";
      const int next = v == "closed" ? 0 : v == "opens" || v == "held" ? 1 : v == "swings open" || v == "open" ? 2 : -1;
      const bool changes = v == "opens" || v == "swings open";
      if (next < 0 || next < level || (next != level) != changes || (v == "opens" && level != 0)) {
        node.failPlain(std::string(expected) + " (" + context + ", the door pulled open)", node.describe());
      }
      level = next;
      return level > 0;
    }
    if (start) {
      if (v != before) node.failPlain("\"" + std::string(before) + "\" (" + context + ")", node.describe());
      return false;
    }
    if (!previous && v != before && v != happens) {
      node.failPlain("\"" + std::string(before) + "\" or \"" + happens + "\" (" + context + ")", node.describe());
    }
    if (previous && v != after) node.failPlain("\"" + std::string(after) + "\" once it has happened (" + context + ")", node.describe());
    return v != before;
  };
  std::vector<std::string> moved;
  auto poseOf = [&](const JsonNode& step, bool previous, bool start, const std::string& context) {
    step.expectObject(start ? "an object with the start pose" : "an object {\"name\", \"root\", \"joints\", ...}");
    learn::RecordedPose p;
    p.root = pointOf(step["root"]);
    const JsonNode joints = step["joints"];
    p.joints = jointsOf(skeleton, joints, context);
    if (start) {
      moved = joints.keys();
    } else if (joints.keys() != moved) {
      std::string names;
      for (const std::string& m : moved) names += (names.empty() ? "" : ", ") + m;
      joints.failPlain("the joints the start records (" + names + ") (" + context + ")", joints.describe());
    }
    p.event = eventOf(step, previous, start, context);
    p.held = pulled && level == 1;
    if (grab) {
      p.has_object = true;
      p.object = pointOf(step["object"]);
    }
    return p;
  };
  r.poses.push_back(poseOf(j["start"], false, true, "at the start"));
  const JsonNode actions = j["actions"];
  actions.expectArray("an array of actions");
  for (std::size_t k = 0; k < actions.size(); ++k) {
    const JsonNode action = actions[k];
    action.expectObject("an object {\"name\", \"root\", \"joints\", ...}");
    const JsonNode nameNode = action["name"];
    const std::string name = nameNode.string();
    const int index = actionNamed(task, nameNode);
    r.actions.push_back(index);
    const std::string context = "in action " + std::to_string(k + 1) + ", '" + name + "'";
    const bool before = r.poses.back().event;
    r.poses.push_back(poseOf(action, before, false, context));
    // The hand closes on the grasp action and on no other (the bake closes it there).
    const bool grasp = task.action(index).dimension == task.eventDimension();
    if (grab && (r.poses.back().event && !before) != grasp) {
      action["hand"].failPlain(std::string(grasp ? "\"closes\" on the grasp action" : "the hand to close only on the grasp action") + " (" + context + ")",
                               action["hand"].describe());
    }
  }
  r.reaches_goal = j["reaches_goal"].boolean();
}

LoadedAction readAction(const JsonDocument& document) {
  const JsonNode j = document.root();
  j.expectObject("a kine-action JSON object");
  const JsonNode format = j["format"];
  if (format.string() != "kine-action") format.fail("\"kine-action\"", format.describe());
  const JsonNode version = j["version"];
  const std::string thisVersion = "version " + std::to_string(kActionFormatVersion);
  if (!version.json().is_number_integer()) version.fail("version 1 or " + std::to_string(kActionFormatVersion), version.describe());
  if (version.json().is_number_unsigned() && version.json().get<std::uint64_t>() > static_cast<std::uint64_t>(kActionFormatVersion)) {
    version.fail(thisVersion + " (the file is from a newer kine: this one reads up to " + thisVersion + ")", version.describe());
  }
  const std::int64_t fileVersion = version.json().get<std::int64_t>();
  if (fileVersion != 1 && fileVersion != kActionFormatVersion) version.fail("version 1 or " + std::to_string(kActionFormatVersion), version.describe());

  OptionFields options(document);
  LoadedAction a;
  const JsonNode ch = j["character"];
  ch.expectObject("an object describing the Biped");
  if (ch["type"].string() != "biped") ch["type"].fail("\"biped\"", ch["type"].describe());
  a.character.height = ch["height"].real(kMinCharacterHeightM, kMaxCharacterHeightM, "metres");
  a.character.root_name = ch["root_name"].string();
  const std::pair<const char*, int*> counts[] = {{"spine_links", &a.character.spine_links}, {"neck_links", &a.character.neck_links},
                                                 {"fingers", &a.character.fingers},         {"finger_links", &a.character.finger_links},
                                                 {"toes", &a.character.toes},               {"toe_links", &a.character.toe_links}};
  for (const auto& [name, field] : counts) {
    *field = ch[name].integer();
    options.add(name, ch[name]);
  }
  for (const char* name : {"height", "root_name"}) options.add(name, ch[name]);
  if (const std::optional<JsonNode> pj = ch.find("proportions")) {
    pj->expectObject("an object of fractions of the height");
    options.add("proportions", *pj);
    BipedProportions& p = a.character.proportions;
    const std::pair<const char*, float*> fields[] = {{"shoulder_height", &p.shoulder_height}, {"chin_height", &p.chin_height},
                                                     {"hip_height", &p.hip_height},           {"knee_height", &p.knee_height},
                                                     {"ankle_height", &p.ankle_height},       {"upper_arm", &p.upper_arm},
                                                     {"forearm", &p.forearm},                 {"hand", &p.hand},
                                                     {"shoulder_width", &p.shoulder_width},   {"hip_width", &p.hip_width},
                                                     {"foot_length", &p.foot_length}};
    for (const auto& [name, field] : fields) {
      *field = (*pj)[name].real();
      options.add(std::string("proportions.") + name, (*pj)[name]);
    }
  }
  const JsonNode armNode = ch["arm"];
  const std::string arm = armNode.string();
  if (arm != "left" && arm != "right" && arm != "both") armNode.fail("\"left\", \"right\" or \"both\"", armNode.describe());

  const JsonNode sc = j["scene"];
  sc.expectObject("an object describing the door scene");
  if (sc["type"].string() != "door") sc["type"].fail("\"door\"", sc["type"].describe());
  const std::pair<const char*, float*> distances[] = {{"wall_distance", &a.scene.wall_distance},   {"wall_thickness", &a.scene.wall_thickness},
                                                      {"wall_width", &a.scene.wall_width},         {"wall_height", &a.scene.wall_height},
                                                      {"door_clearance", &a.scene.door_clearance}, {"knob_size", &a.scene.knob_size}};
  for (const auto& [name, field] : distances) {
    *field = sc[name].real();
    options.add(std::string("door scene ") + name, sc[name]);
  }
  const JsonNode size = sc["door_size"];
  size.expectArray("[width, height, thickness] in metres", 3);
  a.scene.door_width = size[0].real();
  a.scene.door_height = size[1].real();
  a.scene.door_thickness = size[2].real();
  options.add("door scene door_width", size[0]);
  options.add("door scene door_height", size[1]);
  options.add("door scene door_thickness", size[2]);
  a.scene.hinge_on_left = sc["hinge_on_left"].boolean();
  const JsonNode knob = sc["knob"];
  knob.expectArray("[x, y, z] in metres", 3);
  a.scene.knob_height = knob[1].real();
  // The knob's inset from the free edge follows from its x and the door's width.
  a.scene.knob_inset = 0.5f * a.scene.door_width - std::fabs(knob[0].real());
  (void)knob[2].real();
  options.add("door scene knob_height", knob[1]);
  options.add("door scene knob_inset", knob[0]);
  if (const std::optional<JsonNode> open = sc.find("max_open_degrees")) {
    a.scene.max_open_degrees = open->real();
    options.add("door scene max_open_degrees", *open);
  }
  if (const std::optional<JsonNode> swing = sc.find("swing")) {
    const std::string way = swing->string();
    if (way != "away" && way != "toward") swing->fail("\"away\" or \"toward\"", swing->describe());
    a.scene.swing_toward = way == "toward";
  }
  if (const std::optional<JsonNode> obstacles = sc.find("obstacles")) {
    SceneFile copy;
    detail::readObstacles(*obstacles, "", false, copy, options);
    a.scene.obstacles = std::move(copy.options.obstacles);
  }
  if (const std::optional<JsonNode> goal = sc.find("goal")) a.scene.goal = detail::readGoal(*goal, options);
  if (const std::optional<JsonNode> start = sc.find("start")) detail::readStart(*start, a.scene, options);
  if (const std::optional<JsonNode> walls = sc.find("walls")) detail::readWalls(*walls, a.scene, options);
  options.add("door scene", sc);

  const JsonNode t = j["task"];
  t.expectObject("an object of task options");
  learn::TaskOptions& to = a.task_options;
  if (const std::optional<JsonNode> type = t.find("type")) {
    if (type->string() != "door" && type->string() != "grab") type->fail("\"door\" or \"grab\"", type->describe());
    to.kind = learn::parseTaskKind(type->string());
  }
  if (to.kind == learn::TaskKind::kGrab) {
    to.object = t["object"].string();
    to.lift_m = static_cast<float>(t["lift_cm"].real() / 100.0);
    options.add("object", t["object"]);
    options.add("lift_m", t["lift_cm"]);
  }
  const JsonNode control = j["control"], doorModel = t["door_model"];
  try {
    to.control = learn::parseControl(control.string());
  } catch (const std::invalid_argument&) {
    control.fail("fk, ik or fk6", control.describe());
  }
  try {
    to.door = learn::parseDoorModel(doorModel.string());
  } catch (const std::invalid_argument&) {
    doorModel.fail("external or markov", doorModel.describe());
  }
  if (a.scene.swing_toward && to.door != learn::DoorModel::kMarkov && to.kind == learn::TaskKind::kDoor) {
    doorModel.fail("markov (a door that swings toward the character is closed, held or open in the state)", doorModel.describe());
  }
  to.arm = arm == "left" ? Side::kLeft : Side::kRight;
  // Both arms: the one on the knob's side acts first, as kine learn has it.
  to.both_arms = arm == "both";
  if (to.both_arms) to.arm = a.scene.hinge_on_left ? Side::kRight : Side::kLeft;
  to.root_name = a.character.root_name;
  to.step_degrees = t["step_degrees"].real();
  to.walk_step_m = static_cast<float>(t["walk_step_cm"].real() / 100.0);
  to.palm_step_m = static_cast<float>(t["palm_step_cm"].real() / 100.0);
  to.grasp_margin_m = static_cast<float>(t["grasp_margin_cm"].real() / 100.0);
  to.walk_positions = t["walk_positions"].integer();
  // Files without it have the paper's 3 positions ahead of the start.
  to.walk_ahead = 3;
  if (const std::optional<JsonNode> ahead = t.find("walk_ahead")) {
    to.walk_ahead = ahead->integer();
    options.add("walk_ahead", *ahead);
  }
  if (const std::optional<JsonNode> grid = t.find("palm_grid")) {
    to.palm_grid = grid->integer();
    options.add("palm_grid", *grid);
  }
  to.open_degrees = sc["open_degrees"].real();
  const std::pair<const char*, JsonNode> taskFields[] = {{"step_degrees", t["step_degrees"]},     {"walk_step_m", t["walk_step_cm"]},
                                                         {"palm_step_m", t["palm_step_cm"]},       {"grasp_margin_m", t["grasp_margin_cm"]},
                                                         {"walk_positions", t["walk_positions"]}, {"open_degrees", sc["open_degrees"]}};
  for (const auto& [name, node] : taskFields) options.add(name, node);
  a.solved = j["solved"].boolean();
  if (const std::optional<JsonNode> seed = j.find("seed")) a.seed = seed->unsignedInteger();
  try {
    if (to.kind == learn::TaskKind::kGrab) a.task = std::make_unique<learn::GrabTask>(makeBiped(a.character), to, a.scene);
    else a.task = std::make_unique<learn::DoorTask>(makeBiped(a.character), to, a.scene);
  } catch (const std::invalid_argument& e) {
    options.rethrow(e);
  }
  const learn::Task& task = *a.task;
  const Scene& scene = task.world().scene();
  const glm::vec3 knobAt = scene.objects[scene.findObject("knob")].box.center;
  for (std::size_t k = 0; k < 3; ++k) {
    if (std::fabs(knob[k].real() - knobAt[static_cast<int>(k)]) > kMetresTolerance) {
      knob.failPlain("\"scene.knob\" at [" + number(knobAt.x) + ", " + number(knobAt.y) + ", " + number(knobAt.z) +
                         "], where the scene puts the knob",
                     knob.describe());
    }
  }

  a.version = static_cast<int>(fileVersion);
  if (fileVersion == 1) {
    readVersion1(j, task, a);
  } else {
    readRecorded(j, task, a);
  }
  return a;
}

}  // namespace

LoadedAction readActionJson(const std::string& path) {
  try {
    const JsonDocument document(path);
    return readAction(document);
  } catch (const nlohmann::json::exception& e) {  // not expected: every value is checked before use
    throw InputError(path + ": expected a kine-action file, found an error (" + describeJson(e.what()) + ")");
  }
}

}  // namespace kine::formats
