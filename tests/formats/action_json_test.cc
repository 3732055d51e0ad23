#include "formats/action_json.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <regex>

#include <gtest/gtest.h>

#include "formats/action_task.h"
#include "formats/input_error.h"
#include "learn/door_task.h"

namespace kine::formats {
namespace {

learn::DoorTaskOptions withControl(learn::Control control) {
  learn::DoorTaskOptions o;
  o.control = control;
  return o;
}

struct Learned {
  explicit Learned(learn::Control control = learn::Control::kFk) : task{makeBiped(), withControl(control), learn::DoorSceneOptions{}} {}
  BipedOptions character;
  learn::DoorSceneOptions scene;
  learn::TrainingOptions training;
  learn::DoorTask task;
  learn::TrainingResult result = learn::train(task, training);
  nlohmann::ordered_json json() const { return actionToJson(actionFileOf(task, character, scene, training, result, 1, 5)); }
};

TEST(ActionJson, CarriesTheContractFields) {
  const Learned l;
  ASSERT_TRUE(l.result.solved);
  const nlohmann::ordered_json j = l.json();
  EXPECT_EQ(j["format"], "kine-action");
  EXPECT_EQ(j["version"], kActionFormatVersion);
  EXPECT_EQ(j["control"], "fk");
  EXPECT_EQ(j["seed"], 1);
  EXPECT_EQ(j["character"]["height"], 1.75);
  const glm::vec3 knob = l.task.knobPosition();
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(j["scene"]["knob"][k].get<double>(), knob[k], 1e-6);
  ASSERT_EQ(j["actions"].size(), static_cast<std::size_t>(l.result.solution_length));
  for (std::size_t k = 0; k < j["actions"].size(); ++k) {
    const auto& a = j["actions"][k];
    EXPECT_EQ(a["name"], l.task.action(l.result.solution.actions[k]).name);
    EXPECT_EQ(a["step"], static_cast<int>(k) + 1);
    EXPECT_TRUE(a["joints"].contains("Bip01 R UpperArm"));
    EXPECT_TRUE(a["joints"]["Bip01 R Forearm"].contains("flexion"));
  }
  int opens = 0;
  for (const auto& a : j["actions"]) opens += a["door"] == "opens";
  EXPECT_EQ(opens, 1);
  EXPECT_EQ(j["actions"].back()["door"], "open");
  EXPECT_EQ(j["stats"]["states"], 11520);
  EXPECT_EQ(j["stats"]["shortest_possible"], 5);
  EXPECT_EQ(j["fixed_joints"]["Bip01 L UpperArm"]["abduction"], -90.0);
  // The start is the arm hanging.
  EXPECT_EQ(j["start"]["joints"]["Bip01 R UpperArm"]["abduction"], -90.0);
}

TEST(ActionJson, SameSeedSameBytes) {
  const Learned a, b;
  EXPECT_EQ(a.json().dump(2), b.json().dump(2));
}

TEST(ActionJson, JointValuesFollowTheActions) {
  const Learned l;
  const nlohmann::ordered_json j = l.json();
  // Each FK action changes exactly one angle by 20 degrees, or the root by 35 cm.
  nlohmann::ordered_json previous = j["start"];
  for (const auto& a : j["actions"]) {
    int changed = 0;
    for (auto joint = a["joints"].begin(); joint != a["joints"].end(); ++joint) {
      for (auto dof = joint.value().begin(); dof != joint.value().end(); ++dof) {
        const double before = previous["joints"][joint.key()][dof.key()].get<double>();
        if (std::fabs(dof.value().get<double>() - before) > 1e-6) {
          EXPECT_NEAR(std::fabs(dof.value().get<double>() - before), 20.0, 1e-4) << a["name"];
          ++changed;
        }
      }
    }
    const double dz = a["root"][2].get<double>() - previous["root"][2].get<double>();
    if (std::fabs(dz) > 1e-6) {
      EXPECT_NEAR(std::fabs(dz), 0.35, 1e-5) << a["name"];
      ++changed;
    }
    EXPECT_EQ(changed, 1) << a["name"];
    previous = a;
  }
}

std::string writeFile(const std::string& name, const std::string& text) {
  const std::string path = testing::TempDir() + "kine-" + std::to_string(::getpid()) + "-" + name;  // runs in parallel do not share files
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

std::string readError(const std::string& path) {
  try {
    loadAction(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(ActionJson, ReadsBackWhatEachControlWrote) {
  for (const learn::Control control : {learn::Control::kFk, learn::Control::kIk, learn::Control::kFk6}) {
    const Learned l(control);
    ASSERT_TRUE(l.result.solved) << learn::controlName(control);
    const std::string path = writeFile(std::string("roundtrip-") + learn::controlName(control) + ".json", l.json().dump(2));
    const LoadedAction a = loadAction(path);
    EXPECT_EQ(a.file.version, kActionFormatVersion);
    EXPECT_EQ(a.file.options.control, control);
    EXPECT_EQ(a.file.recorded.actions, l.result.solution.actions) << learn::controlName(control);
    EXPECT_TRUE(a.file.recorded.reaches_goal);
    EXPECT_EQ(a.file.learning.seed, 1u);
    // Every recorded value reads back to the float the task computed, to the bit.
    const learn::RecordedAction want = learn::recordSolution(l.task, l.result.solution);
    ASSERT_EQ(a.file.recorded.poses.size(), want.poses.size());
    for (std::size_t k = 0; k < want.poses.size(); ++k) {
      const learn::RecordedPose &got = a.file.recorded.poses[k], &truth = want.poses[k];
      EXPECT_EQ(got.event, truth.event) << k;
      for (int c = 0; c < 3; ++c) EXPECT_EQ(got.root[c], truth.root[c]) << k;
      ASSERT_EQ(got.joints.size(), truth.joints.size());
      for (const learn::JointAngles& t : truth.joints) {
        const auto g = std::find_if(got.joints.begin(), got.joints.end(), [&](const learn::JointAngles& j) { return j.joint == t.joint; });
        ASSERT_NE(g, got.joints.end());
        for (int d = 0; d < t.count; ++d) EXPECT_EQ(g->radians[d], t.radians[d]) << learn::controlName(control) << " pose " << k;
      }
    }
    ASSERT_EQ(a.file.recorded.fixed.size(), 1u);
    EXPECT_EQ(a.file.recorded.fixed[0].radians[0], want.fixed[0].radians[0]);
    EXPECT_TRUE(learn::verifyRecorded(*a.task, a.file.recorded).ok);
  }
}

TEST(ActionJson, FkAnglesAreWrittenAsTheyAreAndIkAnglesWithTheDecimalsTheyNeed) {
  const Learned fk(learn::Control::kFk), ik(learn::Control::kIk);
  // FK angles are whole steps of 20 degrees from -90: written as such.
  EXPECT_EQ(fk.json()["actions"][0]["joints"]["Bip01 R UpperArm"]["abduction"].dump(), "-70.0");
  // Where 4 decimals would not give the same float back, more are written, and only there.
  bool longer = false;
  const nlohmann::ordered_json j = ik.json();  // kept: a range-for over a temporary's member would dangle
  for (const auto& a : j["actions"]) {
    for (const auto& joint : a["joints"]) {
      for (const auto& dof : joint) {
        const double v = dof.get<double>(), v4 = std::round(v * 1e4) / 1e4;
        if (v4 != v) {
          longer = true;
          EXPECT_NE(radiansFromDegrees(v4), radiansFromDegrees(v)) << v;
        }
      }
    }
  }
  EXPECT_TRUE(longer);
}

std::string first(const Learned& l) { return l.task.action(l.result.solution.actions[0]).name; }

TEST(ActionJson, AnEditedPoseIsReadAsWrittenAndVerifyingSaysWhereItDiffers) {
  const Learned l;
  const LoadedAction unedited = loadAction(writeFile("verify-unedited.json", l.json().dump(2)));
  EXPECT_TRUE(learn::verifyRecorded(*unedited.task, unedited.file.recorded).ok);

  nlohmann::ordered_json j = l.json();
  j["actions"][0]["joints"]["Bip01 R Forearm"]["flexion"] = 40;
  const LoadedAction edited = loadAction(writeFile("verify-edited.json", j.dump(2)));
  const std::vector<learn::JointAngles>& joints = edited.file.recorded.poses[1].joints;
  const auto forearm = std::find_if(joints.begin(), joints.end(), [&](const learn::JointAngles& a) { return a.joint == l.task.arm().middle; });
  ASSERT_NE(forearm, joints.end());
  EXPECT_FLOAT_EQ(forearm->radians[0], 40.0f * 3.14159265f / 180.0f);  // what gets baked
  const learn::Verification v = learn::verifyRecorded(*edited.task, edited.file.recorded);
  EXPECT_FALSE(v.ok);
  EXPECT_EQ(v.step, 1);
  EXPECT_NE(v.why.find("Bip01 R Forearm flexion is 40 degrees; the task simulates 0"), std::string::npos) << v.why;

  // An illegal move is read (the poses are what they are); verifying says it is illegal.
  nlohmann::ordered_json illegal = l.json();
  illegal["actions"][0]["name"] = "arm down";
  const LoadedAction down = loadAction(writeFile("verify-illegal.json", illegal.dump(2)));
  const learn::Verification d = learn::verifyRecorded(*down.task, down.file.recorded);
  EXPECT_FALSE(d.ok);
  EXPECT_NE(d.why.find("action 1 'arm down' is not a legal move"), std::string::npos) << d.why;

  // A root moved, the hanging arm lifted, the goal claimed where the actions stop short.
  nlohmann::ordered_json moved = l.json();
  moved["actions"][1]["root"][2] = 5;
  const LoadedAction m = loadAction(writeFile("verify-root.json", moved.dump(2)));
  const std::string second = moved["actions"][1]["name"];
  EXPECT_NE(learn::verifyRecorded(*m.task, m.file.recorded).why.find("after action 2 '" + second + "': the root is at"), std::string::npos);
  nlohmann::ordered_json fixed = l.json();
  fixed["fixed_joints"]["Bip01 L UpperArm"]["abduction"] = 0;
  const LoadedAction f = loadAction(writeFile("verify-fixed.json", fixed.dump(2)));
  EXPECT_NE(learn::verifyRecorded(*f.task, f.file.recorded).why.find("in the fixed joints: Bip01 L UpperArm abduction is 0 degrees; the task holds it at -90"),
            std::string::npos)
      << learn::verifyRecorded(*f.task, f.file.recorded).why;
  // A joint the task does not move, turned: read (and baked), and verifying says so.
  nlohmann::ordered_json head = l.json();
  head["start"]["joints"]["Bip01 Head"] = {{"flexion", 0}, {"lateral_bend", 0}, {"twist", 0}};
  for (auto& a : head["actions"]) a["joints"]["Bip01 Head"] = {{"flexion", 0}, {"lateral_bend", 0}, {"twist", 30}};
  const LoadedAction hd = loadAction(writeFile("verify-head.json", head.dump(2)));
  EXPECT_NE(learn::verifyRecorded(*hd.task, hd.file.recorded).why.find("after action 1 '" + first(l) + "': Bip01 Head twist is 30 degrees; the task does not move it (0)"),
            std::string::npos)
      << learn::verifyRecorded(*hd.task, hd.file.recorded).why;
  nlohmann::ordered_json shorter = l.json();
  shorter["actions"].erase(shorter["actions"].size() - 1);
  const LoadedAction sh = loadAction(writeFile("verify-short.json", shorter.dump(2)));
  EXPECT_NE(learn::verifyRecorded(*sh.task, sh.file.recorded).why.find("the re-simulated actions end before it"), std::string::npos)
      << learn::verifyRecorded(*sh.task, sh.file.recorded).why;
}

// A malformed action.json: the learned file edited at one place. The edit writes "@@" where the
// error must point; raw then replaces it in the text (so that it can be what a writer of JSON
// would never produce: 1e400, a duplicate key). An "@" in raw moves the expected position there
// (and is removed). With raw empty, only "file:line:column: " is checked for the position.
struct ActionEdit {
  const char* name;
  std::function<void(nlohmann::ordered_json&)> edit;
  std::string raw;
  std::vector<std::string> fragments;
};

nlohmann::ordered_json& at(nlohmann::ordered_json& j, const std::string& pointer) {
  return j[nlohmann::ordered_json::json_pointer(pointer)];
}
std::function<void(nlohmann::ordered_json&)> mark(const std::string& pointer) {
  return [pointer](nlohmann::ordered_json& j) { at(j, pointer) = "@@"; };
}
// The same edit in the file marked version 1.
std::function<void(nlohmann::ordered_json&)> v1(std::function<void(nlohmann::ordered_json&)> edit) {
  return [edit](nlohmann::ordered_json& j) {
    j["version"] = 1;
    edit(j);
  };
}
std::string position(const std::string& text, std::size_t offset) {
  int line = 1, column = 1;
  for (std::size_t i = 0; i < offset; ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return std::to_string(line) + ":" + std::to_string(column);
}

TEST(ActionJson, MalformedFilesAreRefusedAtTheirField) {
  const Learned l;
  ASSERT_TRUE(l.result.solved);
  const nlohmann::ordered_json original = l.json();
  const std::string first = original["actions"][0]["name"];  // "arm up": abduction -90 -> -70
  ASSERT_EQ(original["actions"][0]["joints"]["Bip01 R UpperArm"]["abduction"], -70.0);
  ASSERT_EQ(original["actions"][0]["joints"]["Bip01 R Forearm"]["flexion"], 0.0);
  const std::string a1 = "(in action 1, '" + first + "')";
  std::string deep;
  for (int k = 0; k < 200; ++k) deep += k == 127 ? "@[" : "[";  // the root object is the first level
  for (int k = 0; k < 200; ++k) deep += "]";
  const nlohmann::ordered_json knob = original["scene"]["knob"];
  const nlohmann::ordered_json root = original["actions"][0]["root"];

  const ActionEdit cases[] = {
      {"version past 32 bits", mark("/version"), "4294967297", {"newer kine", "for \"version\", found 4294967297"}},
      {"version from the future", mark("/version"), "3", {"newer kine", "found 3"}},
      {"version zero", mark("/version"), "0", {"expected version 1 or 2 for \"version\", found 0"}},
      {"version as text", mark("/version"), "\"1\"", {"expected version 1 or 2 for \"version\", found \"1\""}},
      {"format", mark("/format"), "\"kine-motion\"", {"expected \"kine-action\" for \"format\", found \"kine-motion\""}},
      {"spine links past 32 bits", mark("/character/spine_links"), "4294967298",
       {"expected a whole number from -2147483648 to 2147483647 for \"character.spine_links\", found 4294967298"}},
      {"spine links out of range", mark("/character/spine_links"), "5", {"spine_links: expected 1 to 4, got 5"}},
      {"fingers negative", mark("/character/fingers"), "-1", {"fingers: expected 0 to 5, got -1"}},
      {"height 1e-30", mark("/character/height"), "1e-30",
       {"expected a number of metres from 0.5 to 3 for \"character.height\", found 1e-30"}},
      {"height overflows a double", mark("/character/height"), "1e400", {"expected a number a double can hold, found 1e400"}},
      {"height duplicated", [](nlohmann::ordered_json& j) { j["character"]["@@"] = 1.75; }, "@\"height\": 9, \"x\"",
       {"expected each key once in an object, found \"height\" again"}},
      {"proportion out of range", mark("/character/proportions/upper_arm"), "1.5",
       {"proportions.upper_arm: expected a fraction of the height in (0, 1), got 1.500000"}},
      {"arm", mark("/character/arm"), "\"middle\"", {"expected \"left\", \"right\" or \"both\" for \"character.arm\", found \"middle\""}},
      {"wall distance past a float", mark("/scene/wall_distance"), "1e39",
       {"a number a float can hold", "for \"scene.wall_distance\", found 1e+39"}},
      {"wall distance too close", mark("/scene/wall_distance"), "0.001", {"door scene wall_distance: expected 0.05 to 10 metres, got 0.001"}},
      {"door width", mark("/scene/door_size/0"), "50", {"door scene door_width: expected 0.3 to 5 metres, got 50"}},
      {"door size short", mark("/scene/door_size"), "[0.9, 2]",
       {"expected [width, height, thickness] in metres for \"scene.door_size\", found [0.9,2]"}},
      {"knob not an array", mark("/scene/knob"), "\"x\"", {"expected [x, y, z] in metres for \"scene.knob\", found \"x\""}},
      {"knob off the panel", mark("/scene/knob/1"), "2.5", {"door scene knob_height: expected the knob on the panel, got 2.5"}},
      {"knob not where the scene puts it", mark("/scene/knob"),
       "[" + knob[0].dump() + ", " + knob[1].dump() + ", 9]", {"expected \"scene.knob\" at [", "], where the scene puts the knob, found ["}},
      {"open degrees past the hinge", mark("/scene/open_degrees"), "170", {"open_degrees: expected (0, 100.000000], got 170"}},
      {"control", mark("/control"), "\"fk7\"", {"expected fk, ik or fk6 for \"control\", found \"fk7\""}},
      {"door model", mark("/task/door_model"), "\"ajar\"", {"expected external or markov for \"task.door_model\", found \"ajar\""}},
      {"step degrees zero", mark("/task/step_degrees"), "0", {"step_degrees: expected (0, 90], got 0"}},
      {"walk positions past 32 bits", mark("/task/walk_positions"), "4294967296", {"for \"task.walk_positions\", found 4294967296"}},
      {"seed negative", mark("/seed"), "-1", {"expected a whole number from 0 to 18446744073709551615 for \"seed\", found -1"}},
      {"solved as a number", mark("/solved"), "1", {"expected true or false for \"solved\", found 1"}},
      {"abduction 999", mark("/actions/0/joints/Bip01 R UpperArm/abduction"), "999",
       {"expected Bip01 R UpperArm abduction within its limits, -90 to 90 degrees " + a1 + ", found 999"}},
      {"forearm below its limit", mark("/actions/0/joints/Bip01 R Forearm/flexion"), "-5",
       {"expected Bip01 R Forearm flexion within its limits, 0 to 150 degrees " + a1 + ", found -5"}},
      // Version 1 (rounded angles) is re-simulated on reading and each pose checked.
      {"version 1: angle not the simulated one", v1(mark("/actions/0/joints/Bip01 R Forearm/flexion")), "40",
       {"expected Bip01 R Forearm flexion at 0 degrees as the task simulates it " + a1 + ", found 40"}},
      {"joint value as text", mark("/actions/0/joints/Bip01 R Forearm/flexion"), "\"bent\"",
       {"expected a number of degrees for \"actions[0].joints.Bip01 R Forearm.flexion\", found \"bent\""}},
      {"unknown joint", [](nlohmann::ordered_json& j) { j["actions"][0]["joints"]["@@"] = {{"abduction", 0}}; }, "\"Bip01 R Wing\"",
       {"expected a joint of this Biped " + a1 + ", found \"Bip01 R Wing\""}},
      {"unknown degree of freedom", [](nlohmann::ordered_json& j) { j["actions"][0]["joints"]["Bip01 R Forearm"]["@@"] = 0; }, "\"twist\"",
       {"expected a degree of freedom of Bip01 R Forearm (flexion) " + a1 + ", found \"twist\""}},
      {"missing degree of freedom", [](nlohmann::ordered_json& j) { j["actions"][0]["joints"]["Bip01 R Forearm"].erase("flexion"); }, "",
       {"expected a \"flexion\" field in \"actions[0].joints.Bip01 R Forearm\", found none"}},
      {"unknown action", mark("/actions/0/name"), "\"fly\"", {"expected one of the fk actions (", "for \"actions[0].name\", found \"fly\""}},
      {"version 1: illegal move", v1(mark("/actions/0/name")), "\"arm down\"",
       {"expected a legal move (action 1, 'arm down'), found a collision or a forbidden state"}},
      {"actions not an array", mark("/actions"), "{}", {"expected an array of actions for \"actions\", found an empty object"}},
      {"action not an object", mark("/actions/0"), "7", {"for \"actions[0]\", found 7"}},
      {"version 1: root moved", v1(mark("/actions/0/root")), "[" + root[0].dump() + ", " + root[1].dump() + ", 5]",
       {"as the task simulates it " + a1 + ", found [0.0,", ",5]"}},
      {"root as text", mark("/actions/0/root"), "\"here\"", {"expected [x, y, z] in metres for \"actions[0].root\", found \"here\""}},
      {"fixed joint past its limit", mark("/fixed_joints/Bip01 L UpperArm/abduction"), "-91",
       {"expected Bip01 L UpperArm abduction within its limits, -90 to 90 degrees (in fixed_joints), found -91"}},
      {"start past a limit", mark("/start/joints/Bip01 R UpperArm/flexion"), "181",
       {"expected Bip01 R UpperArm flexion within its limits, -90 to 180 degrees (at the start), found 181"}},
      {"version 1: start not the task's", v1(mark("/start/joints/Bip01 R UpperArm/abduction")), "-70",
       {"expected Bip01 R UpperArm abduction at -90 degrees as the task simulates it (at the start), found -70"}},
      // Version 2 is read as it stands: the event in order, the same joints at every step.
      {"door open at the start", mark("/start/door"), "\"open\"", {"expected \"closed\" (at the start), found \"open\""}},
      {"door open before it opens", mark("/actions/0/door"), "\"open\"",
       {"expected \"closed\" or \"opens\" " + a1 + ", found \"open\""}},
      {"door closed again", mark("/actions/" + std::to_string(original["actions"].size() - 1) + "/door"), "\"closed\"",
       {"expected \"open\" once it has happened"}},
      {"a step without the hand", [](nlohmann::ordered_json& j) { j["actions"][0]["joints"].erase("Bip01 R Hand"); }, "",
       {"expected the joints the start records (Bip01 R Forearm, Bip01 R Hand, Bip01 R UpperArm) " + a1}},
      {"root past 1000 m", mark("/actions/0/root/2"), "5000",
       {"expected a number of metres from -1000 to 1000 for \"actions[0].root[2]\", found 5000"}},
      {"no reaches_goal", [](nlohmann::ordered_json& j) { j.erase("reaches_goal"); }, "", {"expected a \"reaches_goal\" field"}},
      {"no start", [](nlohmann::ordered_json& j) { j.erase("start"); }, "", {"expected a \"start\" field"}},
      {"missing knob", [](nlohmann::ordered_json& j) { j["scene"].erase("knob"); }, "", {"expected a \"knob\" field in \"scene\", found none"}},
      {"nested too deep", [&](nlohmann::ordered_json& j) { j["stats"] = "@@"; }, deep, {"expected at most 128 nested arrays and objects"}},
  };
  const std::regex positioned(R"(^[^\n]*\.json:[0-9]+:[0-9]+: [^\n]*$)");
  int index = 0;
  for (const ActionEdit& c : cases) {
    nlohmann::ordered_json j = original;
    c.edit(j);
    std::string text = j.dump(2);
    std::size_t marker = text.find("\"@@\"");
    if (!c.raw.empty()) {
      ASSERT_NE(marker, std::string::npos) << c.name;
      std::string raw = c.raw;
      if (const std::size_t shift = raw.find('@'); shift != std::string::npos) {
        raw.erase(shift, 1);
        text.replace(marker, 4, raw);
        marker += shift;
      } else {
        text.replace(marker, 4, raw);
      }
    }
    const std::string path = writeFile("bad-action-" + std::to_string(index++) + ".json", text);
    const std::string message = readError(path);
    EXPECT_TRUE(std::regex_match(message, positioned)) << c.name << ": " << message;
    if (!c.raw.empty()) {
      EXPECT_EQ(message.rfind(path + ":" + position(text, marker) + ": ", 0), 0u) << c.name << ": " << message;
    }
    for (const std::string& f : c.fragments) EXPECT_NE(message.find(f), std::string::npos) << c.name << ": " << message;
  }
}

TEST(ActionJson, TheSameFileUnchangedReadsBack) {
  // The table above edits this file; unedited, it must read (else every case proves nothing).
  const Learned l;
  EXPECT_EQ(readError(writeFile("unedited-action.json", l.json().dump(2))), "no error");
}

}  // namespace
}  // namespace kine::formats

namespace kine::formats {
namespace {

// The value written, read back and written again gives the same bytes: every field the writer
// serialises is one the reader returns.
TEST(ActionFile, RoundTripsAsAValue) {
  for (const learn::Control control : {learn::Control::kFk, learn::Control::kIk}) {
    const Learned l(control);
    const ActionFile written = actionFileOf(l.task, l.character, l.scene, l.training, l.result, 1, 5);
    const std::string text = actionToJson(written).dump(2);
    const std::string path = writeFile(std::string("value-") + learn::controlName(control) + ".json", text);
    const ActionFile read = readActionFile(path);
    EXPECT_FALSE(read.resimulate);
    EXPECT_EQ(read.version, kActionFormatVersion);
    EXPECT_EQ(read.action_names, written.action_names);
    EXPECT_EQ(read.event_words, written.event_words);
    EXPECT_EQ(read.event_field, "door");
    EXPECT_EQ(read.recorded.actions, written.recorded.actions);
    EXPECT_EQ(read.stats.states, written.stats.states);
    EXPECT_EQ(read.stats.shortest_possible, 5);
    EXPECT_EQ(read.knob, written.knob);
    EXPECT_EQ(actionToJson(read).dump(2), text) << learn::controlName(control);
  }
}

// The reader makes no task: the loader makes it from the value's options, the task kine learn
// made (the same states and actions).
TEST(ActionFile, TheLoaderMakesTheTaskTheOptionsDescribe) {
  const Learned l;
  const LoadedAction a = loadAction(writeFile("value-task.json", l.json().dump(2)));
  ASSERT_NE(a.task, nullptr);
  EXPECT_EQ(a.task->kind(), learn::TaskKind::kDoor);
  EXPECT_EQ(a.task->stateCount(), l.task.stateCount());
  EXPECT_EQ(a.task->actionCount(), l.task.actionCount());
  for (std::size_t k = 0; k < a.file.recorded.actions.size(); ++k) {
    EXPECT_EQ(a.task->action(a.file.recorded.actions[k]).name, a.file.action_names[k]);
  }
}

// A version-1 file is read as a value marked to be re-simulated; the loader replays it on the
// task and keeps the simulation's poses.
TEST(ActionFile, AVersionOneFileIsMarkedAndReplayedByTheLoader) {
  const Learned l;
  nlohmann::ordered_json j = l.json();
  j["version"] = 1;
  const std::string path = writeFile("value-v1.json", j.dump(2));
  const ActionFile read = readActionFile(path);
  EXPECT_TRUE(read.resimulate);
  EXPECT_EQ(read.version, 1);
  EXPECT_TRUE(read.recorded.poses.empty());
  EXPECT_EQ(read.recorded.actions, l.result.solution.actions);
  const LoadedAction a = loadAction(path);
  EXPECT_FALSE(a.file.resimulate);
  const learn::RecordedAction want = learn::recordSolution(l.task, l.result.solution);
  ASSERT_EQ(a.file.recorded.poses.size(), want.poses.size());
  for (std::size_t k = 0; k < want.poses.size(); ++k) EXPECT_EQ(a.file.recorded.poses[k].root, want.poses[k].root) << k;
  EXPECT_TRUE(learn::verifyRecorded(*a.task, a.file.recorded).ok);
  // Replayed, it is a whole value: written again, it is the version-2 file of the same action.
  EXPECT_EQ(actionToJson(a.file).dump(2), l.json().dump(2));
}

}  // namespace
}  // namespace kine::formats
