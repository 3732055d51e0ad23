// The user's own character, as the foreign tools write it (tests/data/foreign: Blender's glTF
// and BVH exporters, three.js's GLTFExporter, assimp export), through kine as a user runs it,
// and the results read by three.js in node (tests/data/foreign/measure_three.mjs: GLTFLoader,
// the skinned mesh through SkinnedMesh.applyBoneTransform), never by kine's own reader:
// - learn --character solves (fk, ik and fk6), on the character's own proportions;
// - retarget of that action back onto the character with --contacts exits 0, the hand joint
//   within 2 cm of the learned hand over the touch, feet planted;
// - the character three.js draws keeps its height (joints and skinned mesh) within 1%, and
//   stands on the floor;
// - a mocap walk (Blender's BVH) retargeted onto it keeps its size;
// - glTF -> BVH -> glTF keeps the height within 0.5%;
// - a rig built facing -Z gets the motion turned to its facing: it walks forward, and its hand
//   reaches the knob of the door scene turned with it.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/tools/cli_run.h"

namespace {

namespace fs = std::filesystem;
using kine_test::CommandResult;
using kine_test::runKine;
using kine_test::slurpFile;

const std::string kForeign = std::string(KINE_TEST_DATA) + "/foreign/";

std::string work(const std::string& name) {
  const std::string d = testing::TempDir() + "kine_foreign_" + std::to_string(::getpid()) + "/" + name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// three.js's reading of a file (measure_three.mjs's JSON), or null with a failure.
nlohmann::json threeReads(const std::string& file, const std::string& args = "") {
  const std::string command = std::string(KINE_NODE) + " " + kForeign + "measure_three.mjs " + file + " " + args + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  std::string out;
  char buf[4096];
  std::size_t n;
  while (pipe && (n = fread(buf, 1, sizeof buf, pipe)) > 0) out.append(buf, n);
  const int status = pipe ? pclose(pipe) : -1;
  if (status != 0) {
    ADD_FAILURE() << "three.js could not read " << file << ": " << out.substr(0, 2000);
    return nullptr;
  }
  return nlohmann::json::parse(out);
}

nlohmann::json truthOf(const std::string& fixture) { return nlohmann::json::parse(slurpFile(kForeign + fixture + ".truth.json")); }

double distance(const nlohmann::json& a, const nlohmann::json& b) {
  return std::sqrt(std::pow(a[0].get<double>() - b[0].get<double>(), 2) + std::pow(a[1].get<double>() - b[1].get<double>(), 2) +
                   std::pow(a[2].get<double>() - b[2].get<double>(), 2));
}

const nlohmann::json* jointNamed(const nlohmann::json& joints, const std::string& name) {
  for (const nlohmann::json& j : joints) {
    if (j["name"] == name) return &j;
  }
  return nullptr;
}

// The way a character faces at rest, as the tool that wrote it places its hands (its truth):
// left x up, as an angle about +Y from +Z.
double facingAngle(const nlohmann::json& truth) {
  const nlohmann::json &l = truth["rest"]["joints"]["left_hand"]["position"], &r = truth["rest"]["joints"]["right_hand"]["position"];
  const double lx = l[0].get<double>() - r[0].get<double>(), lz = l[2].get<double>() - r[2].get<double>();
  return std::atan2(-lz, lx);  // forward = left x up = (-lz, 0, lx)
}

// A point of a world facing +Z (the Biped's, the learned action's) turned about +Y by `angle`.
nlohmann::json turnedBy(const nlohmann::json& p, double angle) {
  const double x = p[0].get<double>(), y = p[1].get<double>(), z = p[2].get<double>();
  return {std::cos(angle) * x + std::sin(angle) * z, y, -std::sin(angle) * x + std::cos(angle) * z};
}

struct Fixture {
  const char* file;
  const char* left_hand;  // the hand joints' names in the file
  const char* right_hand;
  double units_m = 1.0;   // metres per unit of the file's world (0.01: an FBX's centimetres)
};

const Fixture kHumanoids[] = {
    {"mixamo_blender", "mixamorig:LeftHand", "mixamorig:RightHand"},
    {"mixamo_blender_0012", "mixamorig:LeftHand", "mixamorig:RightHand"},
    {"rigify_blender", "DEF-hand.L", "DEF-hand.R"},
    {"b_family_blender", "b_l_wrist", "b_r_wrist"},
    {"three_uuid", "5193f0ce-d5ef-4d3c-adc3-7eacd31c568c", "0562be33-ebac-4a44-ab3f-5762e2094264"},
    {"assimp_export", "mixamorig:LeftHand", "mixamorig:RightHand"},
    {"fbx_two_skins", "mixamorig:LeftHand", "mixamorig:RightHand", 0.01},
    {"facing_back_blender", "Bone.010", "Bone.020"},  // faces -Z: Blender's default names, roles by shape
};

class ForeignCharacter : public testing::TestWithParam<Fixture> {};

// kine retarget tests/data/foreign/WALK.bvh --to the fixture --contacts: the output, or empty
// with a failure.
std::string retargetWalk(const Fixture& fx, const std::string& walk) {
  const std::string glb = work(std::string(fx.file) + "_" + walk) + "/walk.glb";
  const CommandResult r = runKine("retarget " + kForeign + walk + ".bvh --to " + kForeign + fx.file + ".glb -o " + glb + " --contacts");
  if (r.status != 0) {
    ADD_FAILURE() << fx.file << " " << walk << ": exit " << r.status << "\n" << r.out << r.err;
    return "";
  }
  return glb;
}

// How far `joint` gets from where it is at frame `first` over frames first..last (30 fps), as
// three.js plays `animation` of `glb`; -1 with a failure when three.js cannot say.
double jointSlide(const std::string& glb, const std::string& animation, const std::string& joint, int first, int last) {
  std::string times;
  for (int f = first; f <= last; ++f) times += (times.empty() ? "" : ",") + std::to_string(f / 30.0);
  const nlohmann::json played = threeReads(glb, "--animation " + animation + " --times " + times);
  if (played.is_null()) return -1;
  const nlohmann::json* start = jointNamed(played["samples"][0]["joints"], joint);
  if (!start) {
    ADD_FAILURE() << glb << ": no joint " << joint;
    return -1;
  }
  double slide = 0;
  for (const nlohmann::json& sample : played["samples"]) slide = std::max(slide, distance((*jointNamed(sample["joints"], joint))["position"], (*start)["position"]));
  return slide;
}

TEST_P(ForeignCharacter, LearnsRetargetsWithContactsAndKeepsItsHeightAsThreeJsDrawsIt) {
  const Fixture& fx = GetParam();
  const std::string dir = work(fx.file), rig = kForeign + fx.file + ".glb";
  const nlohmann::json truth = truthOf(fx.file);
  const double meshHeight = truth["rest"]["mesh_height"].get<double>(), unit = fx.units_m;
  for (const char* control : {"fk", "ik", "fk6"}) {
    const std::string out = dir + "/" + control;
    const CommandResult learn = runKine(std::string("learn --control ") + control + " --character " + rig + " --out " + out + " --json");
    ASSERT_EQ(learn.status, 0) << control << ": " << learn.err;
    const nlohmann::json summary = nlohmann::json::parse(learn.out);
    EXPECT_TRUE(summary["solved"].get<bool>()) << control;
    // Learned on the character's own size: the Biped it learns on is as tall as the joints
    // (lowest to highest) three.js puts at rest.
    const nlohmann::json action = nlohmann::json::parse(slurpFile(out + "/action.json"));
    const double learnedHeight = action["character"]["height"].get<double>();
    EXPECT_NEAR(learnedHeight, meshHeight * unit, 0.04 * meshHeight * unit) << control << ": learned on a " << learnedHeight << " m Biped";
  }

  // The fk action back onto the character, with the hand and feet kept.
  const std::string glb = dir + "/retargeted.glb";
  const CommandResult r = runKine("retarget " + dir + "/fk/action.json --to " + rig + " -o " + glb + " --contacts");
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  const nlohmann::json rest = threeReads(glb);
  ASSERT_FALSE(rest.is_null());
  EXPECT_NEAR(rest["rest"]["mesh"]["height"].get<double>(), meshHeight, 0.01 * meshHeight) << "the character kept whole";

  // The action as three.js plays it, at every 5th frame, against the learned hand (kine's own
  // world positions of the source, which is kine's file: the Biped's palm holds the knob).
  const nlohmann::json source = nlohmann::json::parse(runKine("inspect --world --json " + dir + "/fk/action.json").out);
  const nlohmann::json action = nlohmann::json::parse(slurpFile(dir + "/fk/action.json"));
  const bool right = action["character"]["arm"] == "right";
  int sourceHand = -1;
  for (std::size_t k = 0; k < source["joints"].size(); ++k) {
    if (source["joints"][k] == (right ? "Bip01 R Hand" : "Bip01 L Hand")) sourceHand = static_cast<int>(k);
  }
  ASSERT_GE(sourceHand, 0);
  const int frames = static_cast<int>(source["frames"].size());
  std::string times;
  std::vector<int> sampled;
  for (int f = 0; f < frames; f += 5) {
    times += (times.empty() ? "" : ",") + std::to_string(f / 30.0);
    sampled.push_back(f);
  }
  const nlohmann::json played = threeReads(glb, "--animation 'open door' --times " + times);
  ASSERT_FALSE(played.is_null());
  ASSERT_EQ(played["samples"].size(), sampled.size());
  // The touch: from the frame the palm reaches the knob to the one the door has opened, as
  // kine's bake reports them.
  const nlohmann::json baked = nlohmann::json::parse(runKine("inspect --json " + dir + "/fk/action.json").out);
  const int touchFrame = baked["touch_frame"].get<int>(), openFrame = baked["door_open_frame"].get<int>();
  ASSERT_GE(touchFrame, 0);
  // The action faces +Z, as the Biped learned it; the character faces its own way, and the
  // motion (and the knob with it) is turned to it.
  const double facing = facingAngle(truth);
  int touching = 0;
  for (std::size_t k = 0; k < sampled.size(); ++k) {
    const nlohmann::json& sample = played["samples"][k];
    const nlohmann::json& mesh = sample["mesh"];
    // Standing on the floor, as tall as it is (a reach raises the hand above the head only
    // for a short character: the joints' top is compared, the head's end or the head).
    EXPECT_GT(mesh["min"][1].get<double>() * unit, -0.015) << fx.file << " t=" << sample["time"] << ": the feet sink into the floor";
    EXPECT_LT(mesh["min"][1].get<double>() * unit, 0.03) << fx.file << " t=" << sample["time"] << ": the feet float";
    if (k == 0) {
      EXPECT_NEAR(mesh["height"].get<double>(), meshHeight, 0.01 * meshHeight) << "standing at the start";
    }
    const nlohmann::json learnedHand = turnedBy(source["frames"][sampled[k]][sourceHand], facing);
    if (sampled[k] < touchFrame || sampled[k] > openFrame) continue;
    const nlohmann::json* hand = jointNamed(sample["joints"], right ? fx.right_hand : fx.left_hand);
    ASSERT_NE(hand, nullptr);
    const nlohmann::json inMetres = {(*hand)["position"][0].get<double>() * unit, (*hand)["position"][1].get<double>() * unit,
                                     (*hand)["position"][2].get<double>() * unit};
    EXPECT_LT(distance(inMetres, learnedHand), 0.02) << fx.file << " t=" << sample["time"];
    ++touching;
  }
  EXPECT_GT(touching, 0) << "no sampled frame of the touch";

  // With the door scene (a character in metres only): three.js finds the knob where the
  // action had it, turned with the motion to the character's facing, and the hand on it.
  if (unit != 1.0) return;
  const std::string withScene = dir + "/with_scene.glb";
  const CommandResult ws = runKine("retarget " + dir + "/fk/action.json --to " + rig + " -o " + withScene + " --contacts --with-scene");
  ASSERT_EQ(ws.status, 0) << ws.out << ws.err;
  const nlohmann::json atTouch = threeReads(withScene, "--nodes --animation 'open door' --times " + std::to_string(touchFrame / 30.0));
  ASSERT_FALSE(atTouch.is_null());
  const nlohmann::json* knob = jointNamed(atTouch["samples"][0]["joints"], "knob");
  const nlohmann::json* hand = jointNamed(atTouch["samples"][0]["joints"], right ? fx.right_hand : fx.left_hand);
  ASSERT_TRUE(knob && hand) << withScene << ": no knob node or hand joint";
  EXPECT_LT(distance((*knob)["position"], turnedBy(action["scene"]["knob"], facing)), 0.006) << fx.file << ": the knob where the action had it, turned";
  EXPECT_LT(distance((*hand)["position"], turnedBy(source["frames"][touchFrame][sourceHand], facing)), 0.02) << fx.file << ": the hand at the touch";
}

// Blender's walk (a mocap-style BVH: root OFFSET and absolute position channels) onto the
// character: its size kept, its hips as low in the walk as the source's are, relative to each
// standing height, and the feet planted where the source's are.
TEST_P(ForeignCharacter, AMocapWalkKeepsTheCharactersSize) {
  const Fixture& fx = GetParam();
  const nlohmann::json truth = truthOf(fx.file), walk = truthOf("walk_blender");
  const std::string glb = retargetWalk(fx, "walk_blender");
  ASSERT_FALSE(glb.empty());
  const nlohmann::json played = threeReads(glb, "--animation walk_blender --times 0,0.5,1,1.5,2");
  ASSERT_FALSE(played.is_null());
  EXPECT_NEAR(played["rest"]["mesh"]["height"].get<double>(), truth["rest"]["mesh_height"].get<double>(),
              0.01 * truth["rest"]["mesh_height"].get<double>());
  const double sink = walk["walk"]["hips_first_yup"][1].get<double>() / walk["rest"]["hip_height"].get<double>();
  const nlohmann::json* hips = jointNamed(played["samples"][0]["joints"], truth["rest"]["joints"]["hips"]["name"].get<std::string>());
  ASSERT_NE(hips, nullptr);
  const double restHips = truth["rest"]["hip_height"].get<double>();
  EXPECT_NEAR((*hips)["position"][1].get<double>() / restHips, sink, 0.02) << "the hips in the walk, relative to standing";
  for (const nlohmann::json& sample : played["samples"]) {
    EXPECT_GT(sample["mesh"]["min"][1].get<double>() * fx.units_m, -0.015) << fx.file << " t=" << sample["time"];
  }
  // Forward in the character's own facing (a rig facing -Z walks towards -Z): the hips' travel
  // from 0 to 2 s (2.4 m in the source, scaled by the legs) lies along where it faces.
  const nlohmann::json* hipsEnd = jointNamed(played["samples"][4]["joints"], truth["rest"]["joints"]["hips"]["name"].get<std::string>());
  ASSERT_NE(hipsEnd, nullptr);
  const double facing = facingAngle(truth);
  const double dx = ((*hipsEnd)["position"][0].get<double>() - (*hips)["position"][0].get<double>()) * fx.units_m,
               dz = ((*hipsEnd)["position"][2].get<double>() - (*hips)["position"][2].get<double>()) * fx.units_m;
  const double forward = dx * std::sin(facing) + dz * std::cos(facing), travel = std::hypot(dx, dz);
  EXPECT_GT(travel, 1.5) << fx.file << ": the hips travel " << travel << " m in 2 s";
  EXPECT_GT(forward, 0.99 * travel) << fx.file << ": the hips go " << forward << " m forward of " << travel << " m (facing " << facing * 180 / M_PI
                                    << " degrees from +Z)";
  // Each stance Blender's walk plants (its truth: the foot still from one frame to another)
  // is still on the character too: the target's foot joint, as three.js plays it, slides at
  // most 1 cm over the stance.
  const std::string leftFoot = truth["rest"]["joints"]["left_foot"]["name"], rightFoot = truth["rest"]["joints"]["right_foot"]["name"];
  int stances = 0;
  for (const nlohmann::json& planted : walk["planted"]) {
    if (planted["joint"] != "LeftFoot" && planted["joint"] != "RightFoot") continue;
    const int first = planted["first_frame"].get<int>(), last = planted["last_frame"].get<int>();
    if (last - first < 6) continue;  // a stance cut by the clip's start: too short to slide
    const std::string foot = planted["joint"] == "LeftFoot" ? leftFoot : rightFoot;
    const double slide = jointSlide(glb, "walk_blender", foot, first + 1, last - 1);
    ASSERT_GE(slide, 0);
    EXPECT_LE(slide * fx.units_m, 0.01) << fx.file << ": " << foot << " slides over frames " << first << "-" << last;
    ++stances;
  }
  EXPECT_GE(stances, 4);
}

// Captured motion's feet skate: walk_sliding.bvh (Blender's BVH exporter) plants each foot and
// slides it 3.8 cm forward over the stance, as its truth measures. --contacts finds those
// stances from the feet's height and speed as the BVH plays them and holds each foot still on
// the character by IK: as three.js plays kine's output, every stance foot (and its toe) stays
// within 1 cm of where it was at the stance's first frame.
TEST_P(ForeignCharacter, ASlidingMocapSourcesFeetAreHeldPlanted) {
  const Fixture& fx = GetParam();
  const nlohmann::json truth = truthOf(fx.file), walk = truthOf("walk_sliding");
  const std::string glb = retargetWalk(fx, "walk_sliding");
  ASSERT_FALSE(glb.empty());
  const std::string feet[2] = {truth["rest"]["joints"]["left_foot"]["name"], truth["rest"]["joints"]["right_foot"]["name"]};
  int stances = 0;
  for (const nlohmann::json& planted : walk["planted"]) {
    if (planted["joint"] != "LeftFoot" && planted["joint"] != "RightFoot") continue;
    const int first = planted["first_frame"].get<int>(), last = planted["last_frame"].get<int>();
    if (last - first < 6) continue;  // a stance cut by the clip's start
    const double sourceSlide = planted["slide_m"].get<double>();
    EXPECT_GE(sourceSlide, 0.025) << "the source slides";
    EXPECT_LE(sourceSlide, 0.05) << "the source slides";
    const std::string& foot = feet[planted["joint"] == "LeftFoot" ? 0 : 1];
    const double slide = jointSlide(glb, "walk_sliding", foot, first, last);
    ASSERT_GE(slide, 0);
    EXPECT_LE(slide * fx.units_m, 0.01) << fx.file << ": " << foot << " slides " << slide * fx.units_m << " m over frames " << first << "-" << last
                                        << " (the source's " << sourceSlide << " m)";
    std::printf("%s: %s frames %d-%d: source slides %.4f m, kine's output %.4f m\n", fx.file, foot.c_str(), first, last, sourceSlide, slide * fx.units_m);
    ++stances;
  }
  EXPECT_GE(stances, 4);
}

// The FBX-converted character's world is in centimetres (Assimp puts the FBX's 100 on the
// armature node): inspect says so and gives its height in metres, as learn and retarget take it
// (three.js draws it 170 units tall; its joints stand 168.06).
TEST(ForeignUnits, AnFbxConvertedCharacterIsInCentimetres) {
  const nlohmann::json truth = truthOf("fbx_two_skins");
  ASSERT_NEAR(truth["rest"]["mesh_height"].get<double>(), 170.0, 0.01);
  const CommandResult text = runKine("inspect " + kForeign + "fbx_two_skins.glb");
  ASSERT_EQ(text.status, 0) << text.err;
  EXPECT_NE(text.out.find("height 1.681 m (measured by joint role in the rest pose), cm, not glTF's metres (guessed from a 168.1-unit tall rig"),
            std::string::npos)
      << text.out;
  const nlohmann::json j = nlohmann::json::parse(runKine("inspect --json " + kForeign + "fbx_two_skins.glb").out);
  EXPECT_EQ(j["units"], "cm");
  EXPECT_NEAR(j["height_m"].get<double>(), 1.6806, 1e-3);
  const CommandResult learn = runKine("learn --epochs 1 --character " + kForeign + "fbx_two_skins.glb --out " + work("fbx_units") + " --json");
  EXPECT_NE(learn.err.find("units: cm, not glTF's metres (guessed from a 168.1-unit tall rig"), std::string::npos) << learn.err;
  EXPECT_EQ(learn.err.find("not a human height"), std::string::npos) << learn.err;
}

// convert, view and render take the FBX-converted character in its centimetres as learn and
// retarget do, with the same line on stderr, and --units overrides: converted to glTF (metres)
// three.js finds the joints 1.6806 tall where they stand 168.06 units in the input, and as
// 168.06 with --units m; the BVH (kine writes centimetres) is 100 times smaller than with
// --units m (three.js's BVHLoader reads the BVH's rest: its OFFSETs); view's page scales the
// file to metres; render draws with --units cm what it draws guessing.
TEST(ForeignUnits, ConvertViewAndRenderTakeAnFbxConvertedCharacterInCentimetres) {
  const std::string dir = work("fbx_units_commands"), rig = kForeign + "fbx_two_skins.glb";
  const std::string note = rig + ": units: cm, not glTF's metres (guessed from a 168.1-unit tall rig, as a converter from FBX leaves it; --units to set)\n";
  const nlohmann::json original = threeReads(rig);
  ASSERT_FALSE(original.is_null());
  const double units = original["rest"]["joints_bounds"]["height"].get<double>();  // 168.06
  ASSERT_NEAR(units, 168.06, 0.1);

  const CommandResult bvh = runKine("convert " + rig + " -o " + dir + "/x.bvh");
  ASSERT_EQ(bvh.status, 0) << bvh.err;
  EXPECT_NE(bvh.err.find(note), std::string::npos) << bvh.err;
  const CommandResult glb = runKine("convert " + rig + " -o " + dir + "/x.glb");
  ASSERT_EQ(glb.status, 0) << glb.err;
  EXPECT_NE(glb.err.find(note), std::string::npos) << glb.err;
  const nlohmann::json inCm = threeReads(dir + "/x.bvh"), inM = threeReads(dir + "/x.glb");
  ASSERT_FALSE(inCm.is_null() || inM.is_null());
  EXPECT_NEAR(inM["rest"]["joints_bounds"]["height"].get<double>(), 0.01 * units, 0.005 * 0.01 * units) << "glTF in metres";
  // --units m: the file's units as glTF's metres, no guess (a 168 m character, as asked).
  const CommandResult asMetres = runKine("convert " + rig + " --units m -o " + dir + "/m.glb");
  ASSERT_EQ(asMetres.status, 0) << asMetres.err;
  EXPECT_EQ(asMetres.err.find("guessed"), std::string::npos) << asMetres.err;
  ASSERT_EQ(runKine("convert " + rig + " --units m -o " + dir + "/m.bvh").status, 0);
  const nlohmann::json big = threeReads(dir + "/m.glb"), bigBvh = threeReads(dir + "/m.bvh");
  ASSERT_FALSE(big.is_null() || bigBvh.is_null());
  EXPECT_NEAR(big["rest"]["joints_bounds"]["height"].get<double>(), units, 0.005 * units);
  const double cm = inCm["rest"]["joints_bounds"]["height"].get<double>(), asM = bigBvh["rest"]["joints_bounds"]["height"].get<double>();
  EXPECT_NEAR(asM / cm, 100.0, 0.01) << "the BVH of the guessed centimetres against that of --units m";

  const CommandResult view = runKine("view " + rig + " -o " + dir + "/page");
  ASSERT_EQ(view.status, 0) << view.err;
  EXPECT_NE(view.err.find(note), std::string::npos) << view.err;
  const std::string html = slurpFile(dir + "/page/index.html");
  EXPECT_NE(html.find("\"metres_per_unit\":0.01"), std::string::npos) << "the page scales the file to metres";
  const CommandResult viewM = runKine("view " + rig + " --units m -o " + dir + "/page_m");
  ASSERT_EQ(viewM.status, 0) << viewM.err;
  EXPECT_EQ(viewM.err.find("guessed"), std::string::npos) << viewM.err;
  EXPECT_NE(slurpFile(dir + "/page_m/index.html").find("\"metres_per_unit\":1.0"), std::string::npos);

  const CommandResult render = runKine("render " + rig + " -o " + dir + "/strip.png");
  ASSERT_EQ(render.status, 0) << render.err;
  EXPECT_NE(render.err.find(note), std::string::npos) << render.err;
  const CommandResult renderCm = runKine("render " + rig + " --units cm -o " + dir + "/strip_cm.png");
  ASSERT_EQ(renderCm.status, 0) << renderCm.err;
  EXPECT_NE(renderCm.err.find("units: cm (--units), the character 1.681 m tall"), std::string::npos) << renderCm.err;
  EXPECT_EQ(slurpFile(dir + "/strip.png"), slurpFile(dir + "/strip_cm.png")) << "the guess draws what --units cm draws";
}

// A rig whose names say nothing (Blender's Bone, Bone.001, ...) facing -Z: its roles come from
// its shape, and its left is where up x forward points, forward being where the toes point
// (ankle to toe): the joints Blender built as the left limbs (the truth's roles_by_key, at
// x < 0) are the left roles, not mirrored to the right.
TEST(ForeignRoles, ARigFacingMinusZHasItsLeftOnItsLeft) {
  const nlohmann::json truth = truthOf("facing_back_blender");
  ASSERT_LT(truth["rest"]["joints"]["left_hand"]["position"][0].get<double>(), 0.0) << "the fixture faces -Z";
  const CommandResult r = runKine("inspect --roles " + kForeign + "facing_back_blender.glb");
  ASSERT_EQ(r.status, 0) << r.err;
  const std::pair<const char*, const char*> roles[] = {
      {"hips", "hips"},           {"head", "head"},
      {"l_upperarm", "left upper arm"}, {"l_forearm", "left forearm"}, {"l_hand", "left hand"},
      {"r_upperarm", "right upper arm"}, {"r_forearm", "right forearm"}, {"r_hand", "right hand"},
      {"l_thigh", "left thigh"},  {"l_shin", "left calf"},  {"l_foot", "left foot"},
      {"r_thigh", "right thigh"}, {"r_shin", "right calf"}, {"r_foot", "right foot"},
  };
  for (const auto& [key, role] : roles) {
    const std::string joint = truth["roles_by_key"][key].get<std::string>();
    EXPECT_NE(r.out.find("  " + joint + " -> " + role + " (by the rig's shape: no name says it)\n"), std::string::npos)
        << joint << " should be the " << role << ":\n" << r.out;
  }
}

// Blender's Z-up walk is the Y-up walk turned: retargeted, it gives the same motion (the rest
// standing along Z is turned to +Y up, and said), as three.js plays both.
TEST(ForeignWalk, AZUpSourceIsTurnedUpright) {
  const std::string dir = work("zup");
  const std::string rig = kForeign + "mixamo_blender.glb";
  const CommandResult z = runKine("retarget " + kForeign + "walk_zup.bvh --to " + rig + " -o " + dir + "/z.glb --name walk");
  ASSERT_EQ(z.status, 0) << z.err;
  EXPECT_NE(z.err.find("the rest stands along Z (a Z-up file): turned to +Y up"), std::string::npos) << z.err;
  ASSERT_EQ(runKine("retarget " + kForeign + "walk_blender.bvh --to " + rig + " -o " + dir + "/y.glb --name walk").status, 0);
  const nlohmann::json a = threeReads(dir + "/z.glb", "--animation walk --times 0,1,2"), b = threeReads(dir + "/y.glb", "--animation walk --times 0,1,2");
  ASSERT_FALSE(a.is_null() || b.is_null());
  for (std::size_t k = 0; k < a["samples"].size(); ++k) {
    for (const nlohmann::json& j : a["samples"][k]["joints"]) {
      const nlohmann::json* same = jointNamed(b["samples"][k]["joints"], j["name"].get<std::string>());
      ASSERT_NE(same, nullptr);
      EXPECT_LT(distance(j["position"], (*same)["position"]), 0.005) << j["name"] << " at sample " << k;
    }
  }
}

// On every shipped door scene, fk and ik are solvable for the character (the breadth-first
// search's shortest solution, which `learn --json` reports even when one epoch does not learn
// it); fk6 holds fk's states. Learning itself is the test above, on the default door.
TEST_P(ForeignCharacter, SolvableOnEveryShippedDoor) {
  const Fixture& fx = GetParam();
  const std::string dir = work(std::string(fx.file) + "-scenes"), rig = kForeign + fx.file + ".glb";
  const std::string scenes = std::string(KINE_TEST_DATA) + "/../../scenes/";
  for (const char* scene : {"furnished.json", "pull.json", "two_rooms.json"}) {
    for (const char* control : {"fk", "ik"}) {
      const CommandResult learn = runKine(std::string("learn --epochs 1 --control ") + control + " --character " + rig + " --scene " +
                                          scenes + scene + " --out " + dir + " --json");
      ASSERT_FALSE(learn.out.empty()) << scene << " " << control << ": " << learn.err;
      const nlohmann::json summary = nlohmann::json::parse(learn.out);
      EXPECT_TRUE(summary["shortest_possible"].is_number()) << scene << " " << control << ": " << learn.err;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Foreign, ForeignCharacter, testing::ValuesIn(kHumanoids),
                         [](const testing::TestParamInfo<Fixture>& info) { return std::string(info.param.file); });

// glTF -> BVH -> glTF: every joint three.js saw at the start is where it was, within 0.5% of
// the height (the BVH adds an end below each leaf, which the comparison leaves aside).
TEST(ForeignConvert, GltfToBvhToGltfKeepsEveryJointAndTheHeight) {
  const std::string dir = work("roundtrip");
  for (const char* fixture : {"mixamo_blender", "rigify_blender", "three_uuid"}) {
    const std::string rig = kForeign + std::string(fixture) + ".glb";
    const std::string bvh = dir + "/" + fixture + ".bvh", back = dir + "/" + fixture + ".glb";
    ASSERT_EQ(runKine("convert " + rig + " -o " + bvh).status, 0) << fixture;
    ASSERT_EQ(runKine("convert " + bvh + " -o " + back).status, 0) << fixture;
    const nlohmann::json before = threeReads(rig), after = threeReads(back);
    ASSERT_FALSE(before.is_null() || after.is_null());
    const double height = before["rest"]["joints_bounds"]["height"].get<double>();
    int compared = 0;
    for (const nlohmann::json& j : before["rest"]["joints"]) {
      const std::string name = j["name"].get<std::string>();
      const nlohmann::json* same = jointNamed(after["rest"]["joints"], name);
      if (!same && name.size() > 4 && name.compare(name.size() - 4, 4, "_End") == 0) {
        // A leaf named as an end is a BVH End Site, which has no name: read back as its
        // parent's end, at its place.
        for (const nlohmann::json& k : after["rest"]["joints"]) {
          if (distance(k["position"], j["position"]) < 0.005 * height) same = &k;
        }
      }
      ASSERT_NE(same, nullptr) << fixture << ": " << name << " lost";
      EXPECT_LT(distance((*same)["position"], j["position"]), 0.005 * height) << fixture << ": " << name;
      ++compared;
    }
    EXPECT_GE(compared, 18) << fixture;
  }
}

}  // namespace
