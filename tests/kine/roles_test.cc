// Joint roles from the names of the common rig families.
#include "kine/roles.h"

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
      {"LeftAnkle", "left foot"},               {"LThumb", "none"},                          {"LeftHandIndex1", "none"}};
  for (const auto& [name, role] : names) {
    const Skeleton s = chain({"Root", name});
    EXPECT_EQ(roleOf(s, mapRoles(s), name), role) << name;
  }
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
