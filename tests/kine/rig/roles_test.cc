// Joint roles from the names of the common rig families.
#include "kine/rig/roles.h"

#include <glm/vec3.hpp>
#include <gtest/gtest.h>

#include "kine/biped.h"

namespace kine {
namespace {

// A chain root > a > b > ... of the given names (geometry irrelevant here).
Skeleton chain(const std::vector<std::string>& names) {
  RawSkeleton raw;
  for (std::size_t k = 0; k < names.size(); ++k) {
    raw.joints.push_back({names[k], static_cast<int>(k) - 1, {0, 0.1f, 0}, {1, 0, 0, 0}, {}, std::nullopt});
  }
  return buildSkeleton(raw);
}

std::string roleOf(const Skeleton& s, const RoleMap& m, const std::string& name) {
  const auto& r = m.role_of_joint[s.find(name)];
  return r ? roleName(*r) : "none";
}

TEST(Roles, BipedJointsMapAndTheRestIsLeftOver) {
  const Skeleton s = makeBiped();
  const RoleMap m = mapRoles(s);
  const std::pair<const char*, const char*> expected[] = {
      {"Bip01", "none"},          {"Bip01 Pelvis", "hips"},           {"Bip01 Spine", "spine 1"},
      {"Bip01 Spine1", "spine 2"}, {"Bip01 Neck", "neck 1"},           {"Bip01 Head", "head"},
      {"Bip01 L Clavicle", "left clavicle"}, {"Bip01 R UpperArm", "right upper arm"}, {"Bip01 L Forearm", "left forearm"},
      {"Bip01 R Hand", "right hand"}, {"Bip01 L Thigh", "left thigh"},   {"Bip01 R Calf", "right calf"},
      {"Bip01 L Foot", "left foot"}, {"Bip01 R Toe0", "right toe"},     {"Bip01 L Finger0", "none"},
      {"Bip01 HeadNub", "none"}};
  for (const auto& [name, role] : expected) EXPECT_EQ(roleOf(s, m, name), role) << name;
  EXPECT_NO_THROW(requireBodyRoles(s, m));
  EXPECT_EQ(m.chainLength(Role::kSpine), 2);
}

TEST(Roles, NamingFamiliesAreRecognised) {
  const std::pair<const char*, const char*> names[] = {
      {"mixamorig:LeftArm", "left upper arm"}, {"mixamorig:RightForeArm", "right forearm"}, {"mixamorig:Hips", "hips"},
      {"LeftUpLeg", "left thigh"},              {"RightLeg", "right calf"},                  {"LeftToeBase", "left toe"},
      {"LHipJoint", "none"},                    {"LowerBack", "spine 1"},                    {"lhumerus", "left upper arm"},
      {"rfemur", "right thigh"},                {"Bip001_R_Calf", "right calf"},             {"Bip001 L Thigh", "left thigh"},
      {"upperarm.L", "left upper arm"},         {"thigh_r", "right thigh"},                  {"lowerarm_l", "left forearm"},
      {"Left Hand", "left hand"},               {"RightWrist", "right hand"},                {"LeftKnee", "left calf"},
      {"LeftAnkle", "left foot"},               {"LThumb", "none"},                          {"LeftHandIndex1", "none"},
      // Rigify's deform bones, VRM/VRoid, Daz Genesis, the b_ family and Unreal's mannequin,
      // as each family's documentation names them.
      {"DEF-upper_arm.L", "left upper arm"},    {"DEF-forearm.R", "right forearm"},          {"DEF-shin.L", "left calf"},
      {"DEF-upper_arm.L.001", "none"},          {"J_Bip_L_UpperArm", "left upper arm"},      {"J_Bip_R_LowerLeg", "right calf"},
      {"J_Bip_C_Hips", "hips"},                 {"J_Bip_C_UpperChest", "spine 1"},           {"lShldrBend", "left upper arm"},
      {"rForearmBend", "right forearm"},        {"lThighBend", "left thigh"},                {"rShin", "right calf"},
      {"lShldrTwist", "none"},                  {"abdomenLower", "spine 1"},                 {"b_l_arm", "left upper arm"},
      {"b_r_wrist", "right hand"},              {"b_l_upleg", "left thigh"},                 {"b_root", "none"},
      {"upperarm_r", "right upper arm"},        {"calf_l", "left calf"},                     {"ball_r", "right toe"}};
  for (const auto& [name, role] : names) {
    const Skeleton s = chain({"Root", name});
    EXPECT_EQ(roleOf(s, mapRoles(s), name), role) << name;
  }
}

// Rigify's spine chain: DEF-spine is the hips, .001-.003 the spine, .004-.005 the neck, .006 the head.
TEST(Roles, RigifysSpineChainIsHipsSpineNeckAndHead) {
  const Skeleton s = chain({"DEF-spine", "DEF-spine.001", "DEF-spine.002", "DEF-spine.003", "DEF-spine.004", "DEF-spine.005", "DEF-spine.006"});
  const RoleMap m = mapRoles(s);
  const std::pair<const char*, const char*> expected[] = {{"DEF-spine", "hips"},           {"DEF-spine.001", "spine 1"}, {"DEF-spine.003", "spine 3"},
                                                          {"DEF-spine.004", "neck 1"},     {"DEF-spine.005", "neck 2"},  {"DEF-spine.006", "head"}};
  for (const auto& [name, role] : expected) EXPECT_EQ(roleOf(s, m, name), role) << name;
}

// Names that say nothing: the T-pose's shape gives the body. The truth is the builder's.
TEST(Roles, TheShapeOfATPoseGivesTheBodyWhenNoNameDoes) {
  RawSkeleton raw;
  auto add = [&](const char* name, int parent, glm::vec3 offset) {
    raw.joints.push_back({name, parent, offset, {1, 0, 0, 0}, {}, std::nullopt});
    return static_cast<int>(raw.joints.size()) - 1;
  };
  const int root = add("n0", -1, {0, 0, 0});
  const int hips = add("n1", root, {0, 1.0f, 0});
  const int spine = add("n2", hips, {0, 0.15f, 0});
  const int chest = add("n3", spine, {0, 0.2f, 0});
  const int neck = add("n4", chest, {0, 0.15f, 0});
  add("n5", neck, {0, 0.1f, 0});
  for (const float side : {1.0f, -1.0f}) {
    const int up = add(side > 0 ? "n6" : "n9", chest, {side * 0.18f, 0.1f, 0});
    const int fore = add(side > 0 ? "n7" : "n10", up, {side * 0.28f, 0, 0});
    add(side > 0 ? "n8" : "n11", fore, {side * 0.26f, 0, 0});
    const int thigh = add(side > 0 ? "n12" : "n15", hips, {side * 0.09f, -0.05f, 0});
    const int shin = add(side > 0 ? "n13" : "n16", thigh, {0, -0.43f, 0});
    const int foot = add(side > 0 ? "n14" : "n17", shin, {0, -0.43f, 0});
    add(side > 0 ? "n18" : "n19", foot, {0, -0.06f, 0.14f});
  }
  const Skeleton s = buildSkeleton(raw);
  const RoleMap m = mapRoles(s);
  const std::pair<const char*, const char*> expected[] = {
      {"n0", "none"},           {"n1", "hips"},           {"n2", "spine 1"},         {"n3", "spine 2"},        {"n4", "neck 1"},
      {"n5", "head"},           {"n6", "left upper arm"}, {"n7", "left forearm"},    {"n8", "left hand"},      {"n9", "right upper arm"},
      {"n11", "right hand"},    {"n12", "left thigh"},    {"n13", "left calf"},      {"n14", "left foot"},     {"n18", "left toe"},
      {"n17", "right foot"},    {"n19", "right toe"}};
  for (const auto& [name, role] : expected) EXPECT_EQ(roleOf(s, m, name), role) << name;
  EXPECT_TRUE(m.by_shape[s.find("n1")]);
  // A mapping file is the user's word: the shape does not replace it.
  const RoleMap mapped = mapRoles(s, {{"n2", "hips"}});
  EXPECT_EQ(roleOf(s, mapped, "n2"), "hips");
}

TEST(Roles, ShoulderIsAClavicleUnlessTheRigHasCollars) {
  const Skeleton mixamo = chain({"Hips", "LeftShoulder", "LeftArm"});
  EXPECT_EQ(roleOf(mixamo, mapRoles(mixamo), "LeftShoulder"), "left clavicle");
  const Skeleton cs = chain({"Hips", "LeftCollar", "LeftShoulder", "LeftElbow"});
  const RoleMap m = mapRoles(cs);
  EXPECT_EQ(roleOf(cs, m, "LeftCollar"), "left clavicle");
  EXPECT_EQ(roleOf(cs, m, "LeftShoulder"), "left upper arm");
  EXPECT_EQ(roleOf(cs, m, "LeftElbow"), "left forearm");
}

TEST(Roles, MappingFileOverridesAndBadNamesAreErrors) {
  const Skeleton s = chain({"Root", "Thing", "Other"});
  const RoleMap m = mapRoles(s, {{"Thing", "left upper arm"}, {"Other", "spine 1"}});
  EXPECT_EQ(roleOf(s, m, "Thing"), "left upper arm");
  EXPECT_EQ(roleOf(s, m, "Other"), "spine 1");
  try {
    mapRoles(s, {{"Nope", "hips"}, {"AlsoNope", "head"}});
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'Nope', 'AlsoNope'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(mapRoles(s, {{"Thing", "left tail"}}), std::invalid_argument);
  EXPECT_THROW(parseRole("hips 2"), std::invalid_argument);
  EXPECT_EQ(roleName(parseRole("right upper arm")), "right upper arm");
  EXPECT_EQ(roleName(parseRole("Spine 3")), "spine 3");
}

TEST(Roles, MissingRolesAreListedWithTheNamesSeen) {
  const Skeleton s = chain({"Hips", "Spine", "LeftArm"});
  try {
    requireBodyRoles(s, mapRoles(s));
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("left forearm"), std::string::npos) << what;
    EXPECT_NE(what.find("right foot"), std::string::npos) << what;
    EXPECT_EQ(what.find("left upper arm,"), std::string::npos) << what;  // present, so not missing
    EXPECT_NE(what.find("joints seen: Hips, Spine, LeftArm"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace kine
