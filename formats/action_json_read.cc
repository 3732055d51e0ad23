// Reading action.json back into a formats::ActionFile (formats/action_json.h): the options
// checked by making the task they describe, version 2's recorded poses as the file has them,
// version 1's actions by name (checkVersion1 checks its poses against the task's replay).
#include <algorithm>
#include <cmath>
#include <iterator>
#include <optional>
#include <sstream>

#include "formats/action_json.h"
#include "formats/json_input.h"
#include "formats/detail/scene_json.h"
#include "formats/input_error.h"
#include "formats/scene_json.h"
#include "formats/character_json.h"
#include "learn/make_task.h"

namespace kine::formats {

namespace {

double round4(double v) {
  const double r = std::round(v * 1e4) / 1e4;
  return r == 0.0 ? 0.0 : r;
}
constexpr double kPi = 3.14159265358979323846;
// As version 1 wrote them and as messages show limits.
double degreesOf(float radians) { return round4(radians * 180.0 / kPi); }


std::string quoted(const std::string& s) { return describeJson(s); }
std::string number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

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

// The acting arm's recorded angles (a version-1 file's) are the ones the task simulates: the
// first three joints of the simulated pose (upper arm, forearm, hand).
void checkArm(const Skeleton& s, const std::vector<learn::JointAngles>& simulated, const JsonNode& joints, const std::string& context) {
  for (std::size_t a = 0; a < 3; ++a) {
    const learn::JointAngles& joint = simulated[a];
    const JsonNode recorded = joints[s.name(joint.joint)];
    const std::span<const Dof> dofs = s.dofs(joint.joint);
    for (std::size_t k = 0; k < dofs.size(); ++k) {
      const JsonNode value = recorded[dofs[k].name];
      const double angle = degreesOf(joint.radians[k]);
      if (std::fabs(value.json().get<double>() - angle) > kDegreesTolerance) {
        value.failPlain(s.name(joint.joint) + " " + dofs[k].name + " at " + number(angle) + " degrees as the task simulates it (" + context + ")",
                        value.describe());
      }
    }
  }
}

// Version 2 records each pose exactly: it is read as it stands, nothing re-simulated (that is
// kine inspect --verify, learn::verifyRecorded).
void readRecorded(const JsonNode& j, const learn::Task& task, ActionFile& f) {
  const Skeleton& skeleton = task.skeleton();
  const bool moves = task.movedObject() >= 0;
  learn::RecordedAction& r = f.recorded;
  if (const std::optional<JsonNode> fixed = j.find("fixed_joints")) r.fixed = jointsOf(skeleton, *fixed, "in fixed_joints");
  // The event as a step records it: the door "closed", "opens" (this action unlatches it) or
  // "open" (pulled: "held", "swings open" too); the hand "open", "closes" or "holding".
  const std::string field = task.eventField();
  auto eventOf = [&](const JsonNode& step, learn::EventStage was, bool start, const std::string& context, learn::RecordedPose& p) {
    const JsonNode node = step[field];
    const std::string v = node.string();
    const learn::Task::EventWordRead read = task.readEventWord(was, v, start);
    if (!read.ok) node.failPlain(read.expected + " (" + context + read.note + ")", node.describe());
    p.event = read.stage != learn::EventStage::kBefore;
    p.held = read.stage == learn::EventStage::kHeld;
    f.event_words.push_back(v);
  };
  std::vector<std::string> moved;
  auto poseOf = [&](const JsonNode& step, learn::EventStage was, bool start, const std::string& context) {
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
    eventOf(step, was, start, context, p);
    if (moves) {
      p.has_object = true;
      p.object = pointOf(step["object"]);
    }
    return p;
  };
  r.poses.push_back(poseOf(j["start"], learn::EventStage::kBefore, true, "at the start"));
  const JsonNode actions = j["actions"];
  actions.expectArray("an array of actions");
  for (std::size_t k = 0; k < actions.size(); ++k) {
    const JsonNode action = actions[k];
    action.expectObject("an object {\"name\", \"root\", \"joints\", ...}");
    const JsonNode nameNode = action["name"];
    const std::string name = nameNode.string();
    const int index = actionNamed(task, nameNode);
    r.actions.push_back(index);
    f.action_names.push_back(name);
    const std::string context = "in action " + std::to_string(k + 1) + ", '" + name + "'";
    const bool before = r.poses.back().event;
    r.poses.push_back(poseOf(action, learn::eventStage(r.poses.back()), false, context));
    // The hand closes on the grasp action and on no other (the bake closes it there).
    const bool grasp = task.action(index).dimension == task.eventDimension();
    if (!task.eventOnTouch() && (r.poses.back().event && !before) != grasp) {
      action[field].failPlain(std::string(grasp ? "\"closes\" on the grasp action" : "the hand to close only on the grasp action") + " (" + context + ")",
                               action[field].describe());
    }
  }
  r.reaches_goal = j["reaches_goal"].boolean();
  // In the order the task records them (the acting arm, then the other), as the writer writes
  // them: the file's object keys read back sorted.
  const int arms[] = {task.arm().upper, task.arm().middle, task.arm().end, task.otherArm().upper, task.otherArm().middle, task.otherArm().end};
  auto rank = [&](const learn::JointAngles& a) {
    const int* at = std::find(std::begin(arms), std::end(arms), a.joint);
    return at != std::end(arms) ? static_cast<int>(at - std::begin(arms)) : 6 + a.joint;
  };
  auto byRank = [&](const learn::JointAngles& a, const learn::JointAngles& b) { return rank(a) < rank(b); };
  std::stable_sort(r.fixed.begin(), r.fixed.end(), byRank);
  for (learn::RecordedPose& p : r.poses) std::stable_sort(p.joints.begin(), p.joints.end(), byRank);
}

// "format" and "version": a kine-action file of version 1 or this one.
std::int64_t readVersion(const JsonNode& j) {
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

  return fileVersion;
}

// "character": the Biped; returns its "arm" (left, right or both).
std::string readCharacter(const JsonNode& j, OptionFields& options, BipedOptions& character) {
  const JsonNode ch = j["character"];
  ch.expectObject("an object describing the Biped");
  if (ch["type"].string() != "biped") ch["type"].fail("\"biped\"", ch["type"].describe());
  character.height = ch["height"].real(kMinCharacterHeightM, kMaxCharacterHeightM, "metres");
  character.root_name = ch["root_name"].string();
  const std::pair<const char*, int*> counts[] = {{"spine_links", &character.spine_links}, {"neck_links", &character.neck_links},
                                                 {"fingers", &character.fingers},         {"finger_links", &character.finger_links},
                                                 {"toes", &character.toes},               {"toe_links", &character.toe_links}};
  for (const auto& [name, field] : counts) {
    *field = ch[name].integer();
    options.add(name, ch[name]);
  }
  for (const char* name : {"height", "root_name"}) options.add(name, ch[name]);
  if (const std::optional<JsonNode> pj = ch.find("proportions")) {
    pj->expectObject("an object of fractions of the height");
    options.add("proportions", *pj);
    BipedProportions& p = character.proportions;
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

  return arm;
}

// "scene": the door scene; returns its "knob", checked against the scene once the task is made.
JsonNode readScene(const JsonNode& j, OptionFields& options, learn::DoorSceneOptions& scene) {
  const JsonNode sc = j["scene"];
  sc.expectObject("an object describing the door scene");
  if (sc["type"].string() != "door") sc["type"].fail("\"door\"", sc["type"].describe());
  const std::pair<const char*, float*> distances[] = {{"wall_distance", &scene.wall_distance},   {"wall_thickness", &scene.wall_thickness},
                                                      {"wall_width", &scene.wall_width},         {"wall_height", &scene.wall_height},
                                                      {"door_clearance", &scene.door_clearance}, {"knob_size", &scene.knob_size}};
  for (const auto& [name, field] : distances) {
    *field = sc[name].real();
    options.add(std::string("door scene ") + name, sc[name]);
  }
  const JsonNode size = sc["door_size"];
  size.expectArray("[width, height, thickness] in metres", 3);
  scene.door_width = size[0].real();
  scene.door_height = size[1].real();
  scene.door_thickness = size[2].real();
  options.add("door scene door_width", size[0]);
  options.add("door scene door_height", size[1]);
  options.add("door scene door_thickness", size[2]);
  scene.hinge_on_left = sc["hinge_on_left"].boolean();
  const JsonNode knob = sc["knob"];
  knob.expectArray("[x, y, z] in metres", 3);
  scene.knob_height = knob[1].real();
  // The knob's inset from the free edge follows from its x and the door's width.
  scene.knob_inset = 0.5f * scene.door_width - std::fabs(knob[0].real());
  (void)knob[2].real();
  options.add("door scene knob_height", knob[1]);
  options.add("door scene knob_inset", knob[0]);
  if (const std::optional<JsonNode> open = sc.find("max_open_degrees")) {
    scene.max_open_degrees = open->real();
    options.add("door scene max_open_degrees", *open);
  }
  if (const std::optional<JsonNode> swing = sc.find("swing")) {
    const std::string way = swing->string();
    if (way != "away" && way != "toward") swing->fail("\"away\" or \"toward\"", swing->describe());
    scene.swing_toward = way == "toward";
  }
  if (const std::optional<JsonNode> obstacles = sc.find("obstacles")) {
    SceneFile copy;
    detail::readObstacles(*obstacles, "", false, copy, options);
    scene.obstacles = std::move(copy.options.obstacles);
  }
  if (const std::optional<JsonNode> goal = sc.find("goal")) scene.goal = detail::readGoal(*goal, options);
  if (const std::optional<JsonNode> start = sc.find("start")) detail::readStart(*start, scene, options);
  if (const std::optional<JsonNode> walls = sc.find("walls")) detail::readWalls(*walls, scene, options);
  options.add("door scene", sc);

  return knob;
}

// "task" (and "control", "scene.open_degrees"): the task's options.
learn::TaskOptions readTaskOptions(const JsonNode& j, const std::string& arm, const BipedOptions& character, const learn::DoorSceneOptions& scene,
                                   OptionFields& options) {
  const JsonNode sc = j["scene"];
  const JsonNode t = j["task"];
  t.expectObject("an object of task options");
  learn::TaskOptions to;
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
  if (scene.swing_toward && to.door != learn::DoorModel::kMarkov && to.kind == learn::TaskKind::kDoor) {
    doorModel.fail("markov (a door that swings toward the character is closed, held or open in the state)", doorModel.describe());
  }
  to.arm = arm == "left" ? Side::kLeft : Side::kRight;
  // Both arms: the one on the knob's side acts first, as kine learn has it.
  to.both_arms = arm == "both";
  if (to.both_arms) to.arm = scene.hinge_on_left ? Side::kRight : Side::kLeft;
  to.root_name = character.root_name;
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
  return to;
}

void checkKnob(const JsonNode& knob, const learn::Task& task) {
  const Scene& scene = task.world().scene();
  const glm::vec3 knobAt = scene.objects[scene.findObject("knob")].box.center;
  for (std::size_t k = 0; k < 3; ++k) {
    if (std::fabs(knob[k].real() - knobAt[static_cast<int>(k)]) > kMetresTolerance) {
      knob.failPlain("\"scene.knob\" at [" + number(knobAt.x) + ", " + number(knobAt.y) + ", " + number(knobAt.z) +
                         "], where the scene puts the knob",
                     knob.describe());
    }
  }

}

// Version 1: the actions by name; their poses are checked against the task's replay
// (checkVersion1).
void readActionNames(const JsonNode& j, const learn::Task& task, ActionFile& f) {
  const JsonNode actions = j["actions"];
  actions.expectArray("an array of actions");
  for (std::size_t k = 0; k < actions.size(); ++k) {
    const JsonNode action = actions[k];
    action.expectObject("an object {\"name\", \"root\", \"joints\", ...}");
    const JsonNode nameNode = action["name"];
    f.recorded.actions.push_back(actionNamed(task, nameNode));
    f.action_names.push_back(nameNode.string());
  }
}

// "learning" and "stats", as far as the file has them (what kine writes; neither is needed to
// bake, so a file without them is read as it always was).
void readOutcome(const JsonNode& j, ActionFile& f) {
  const nlohmann::json& root = j.json();
  auto intOf = [](const nlohmann::json& o, const char* key, int& field) {
    if (o.is_object() && o.contains(key) && o[key].is_number_integer()) field = o[key].get<int>();
  };
  if (root.contains("learning") && root["learning"].is_object()) {
    const nlohmann::json& l = root["learning"];
    auto realOf = [](const nlohmann::json& o, const char* key, auto& field) {
      if (o.is_object() && o.contains(key) && o[key].is_number()) field = o[key].get<std::remove_reference_t<decltype(field)>>();
    };
    realOf(l, "gamma", f.learning.gamma);
    realOf(l, "alpha", f.learning.alpha);
    if (l.contains("epsilon")) {
      realOf(l["epsilon"], "start", f.learning.exploration.start);
      realOf(l["epsilon"], "end", f.learning.exploration.end);
      realOf(l["epsilon"], "decay_epochs", f.learning.exploration.decay_epochs);
    }
    intOf(l, "max_epochs", f.learning.max_epochs);
    intOf(l, "step_cap", f.learning.step_cap);
    intOf(l, "random_start_epochs", f.learning.random_start_epochs);
    intOf(l, "stable_epochs", f.learning.stable_epochs);
  }
  if (root.contains("variant")) intOf(root, "variant", f.variant);
  if (root.contains("stats") && root["stats"].is_object()) {
    const nlohmann::json& s = root["stats"];
    intOf(s, "epochs_to_solution", f.stats.epochs_to_solution);
    intOf(s, "epochs_run", f.stats.epochs_run);
    intOf(s, "solution_length", f.stats.solution_length);
    intOf(s, "shortest_possible", f.stats.shortest_possible);
    if (s.contains("states_visited") && s["states_visited"].is_number_unsigned()) f.stats.states_visited = s["states_visited"].get<std::size_t>();
  }
}

ActionFile readAction(const JsonDocument& document) {
  const JsonNode j = document.root();
  const std::int64_t fileVersion = readVersion(j);
  OptionFields options(document);
  ActionFile f;
  const std::string arm = readCharacter(j, options, f.character);
  const JsonNode knob = readScene(j, options, f.scene);
  const learn::TaskOptions to = readTaskOptions(j, arm, f.character, f.scene, options);
  f.solved = j["solved"].boolean();
  if (const std::optional<JsonNode> seed = j.find("seed")) f.learning.seed = seed->unsignedInteger();
  // The task the options make, to check them (its constructor's message at the option's place),
  // the knob, the actions' names and the event's words.
  std::unique_ptr<learn::Task> made;
  try {
    made = learn::makeTask(to.kind, makeBiped(f.character), to, f.scene);
  } catch (const std::invalid_argument& e) {
    options.rethrow(e);
  }
  const learn::Task& task = *made;
  checkKnob(knob, task);
  f.options = task.options();
  f.options.walk_positions = task.space().dimension(task.walkDimension()).count;
  const Scene& scene = task.world().scene();
  f.knob = scene.objects[scene.findObject("knob")].box.center;
  f.hinge_pivot = scene.hinges[0].pivot;
  f.hinge_axis = scene.hinges[0].axis;
  f.stats.states = task.stateCount();
  f.stats.actions_per_state = task.actionCount();
  f.learning.random_start_epochs = learn::resolved(learn::TrainingOptions{}, to.control).random_start_epochs;
  readOutcome(j, f);
  f.event_field = task.eventField();
  f.version = static_cast<int>(fileVersion);
  f.resimulate = fileVersion == 1;
  if (f.resimulate) {
    readActionNames(j, task, f);
  } else {
    readRecorded(j, task, f);
  }
  return f;
}

}  // namespace

ActionFile readActionFile(const std::string& path) {
  try {
    const JsonDocument document(path);
    return readAction(document);
  } catch (const nlohmann::json::exception& e) {  // not expected: every value is checked before use
    throw InputError(path + ": expected a kine-action file, found an error (" + describeJson(e.what()) + ")");
  }
}

namespace {

// Version 1 recorded its angles rounded to 1e-4 degrees: each recorded pose is checked against
// the task's replay of the actions, in order, up to the first that is not a legal move.
void checkReplay(const JsonNode& j, const learn::Task& task, const learn::Replay& replay, const learn::RecordedAction& simulated) {
  // Recorded poses: within the joints' limits, and the acting arm where the simulation puts it.
  const Skeleton& skeleton = task.skeleton();
  if (const std::optional<JsonNode> fixed = j.find("fixed_joints")) checkLimits(skeleton, *fixed, "in fixed_joints");
  if (const std::optional<JsonNode> start = j.find("start")) {
    start->expectObject("an object with the start pose");
    checkLimits(skeleton, (*start)["joints"], "at the start");
    checkArm(skeleton, simulated.poses[0].joints, (*start)["joints"], "at the start");
    checkRoot((*start)["root"], simulated.poses[0].root, "at the start");
  }
  const JsonNode actions = j["actions"];
  for (std::size_t k = 0; k < actions.size(); ++k) {
    const JsonNode action = actions[k];
    const JsonNode nameNode = action["name"];
    const std::string context = "action " + std::to_string(k + 1) + ", '" + nameNode.string() + "'";
    if (replay.failed == static_cast<int>(k)) {
      if (replay.goal_before_end) nameNode.failPlain("the move that reaches the goal last (" + context + ")", "more actions after it");
      nameNode.failPlain("a legal move (" + context + ")", "a collision or a forbidden state");
    }
    const learn::RecordedPose& before = simulated.poses[k];
    const learn::RecordedPose& pose = simulated.poses[k + 1];
    checkLimits(skeleton, action["joints"], "in " + context);
    checkArm(skeleton, pose.joints, action["joints"], "in " + context);
    checkRoot(action["root"], pose.root, "in " + context);
    if (pose.has_object) {
      // The hand and the object where the simulation has them.
      const JsonNode hand = action[task.eventField()];
      const std::string expected = task.eventWord(learn::eventStage(before), learn::eventStage(pose), false);
      if (hand.string() != expected) hand.failPlain("\"" + expected + "\" as the task simulates it (" + context + ")", hand.describe());
      const glm::vec3 at = pose.object;
      const JsonNode object = action["object"];
      object.expectArray("[x, y, z] in metres", 3);
      for (std::size_t c = 0; c < 3; ++c) {
        if (std::fabs(object[c].real() - at[static_cast<int>(c)]) > kMetresTolerance) {
          object.failPlain("the " + task.options().object + " at [" + number(at.x) + ", " + number(at.y) + ", " + number(at.z) +
                               "] as the task simulates it (" + context + ")",
                           object.describe());
        }
      }
    }
  }
}

}  // namespace

void checkVersion1(const std::string& path, const learn::Task& task, const learn::Replay& replay, ActionFile& file) {
  // The poses as far as the replay went (the one that fails is said at its action).
  learn::RecordedAction simulated = learn::recordSolution(task, replay.solution);
  try {
    const JsonDocument document(path);
    checkReplay(document.root(), task, replay, simulated);
  } catch (const nlohmann::json::exception& e) {  // not expected: every value is checked before use
    throw InputError(path + ": expected a kine-action file, found an error (" + describeJson(e.what()) + ")");
  }
  file.recorded = std::move(simulated);
  file.resimulate = false;
  // The words the task gives the simulation's events, as a version-2 file has them.
  const std::vector<learn::RecordedPose>& poses = file.recorded.poses;
  file.event_words.assign(1, task.eventWord(learn::EventStage::kBefore, learn::EventStage::kBefore, true));
  for (std::size_t k = 1; k < poses.size(); ++k) {
    file.event_words.push_back(task.eventWord(learn::eventStage(poses[k - 1]), learn::eventStage(poses[k]), false));
  }
}

}  // namespace kine::formats
