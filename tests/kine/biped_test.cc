// The Biped factory: names and parents, structure options, proportions and limits.
#include "kine/biped.h"

#include <gtest/gtest.h>

#include "kine/fk.h"

namespace kine {
namespace {

using namespace anthropometry;

glm::vec3 restPosition(const Skeleton& s, const std::string& name) {
  const int j = s.find(name);
  EXPECT_GE(j, 0) << name;
  const Pose pose(s);
  return j >= 0 ? pose.world[j].translation : glm::vec3(NAN);
}

TEST(Biped, DefaultNamesAndParentsAreGolden) {
  const Skeleton s = makeBiped();
  const std::vector<std::pair<std::string, std::string>> golden = {
      {"Bip01", ""},
      {"Bip01 Pelvis", "Bip01"},
      {"Bip01 Spine", "Bip01 Pelvis"},
      {"Bip01 Spine1", "Bip01 Spine"},
      {"Bip01 Neck", "Bip01 Spine1"},
      {"Bip01 Head", "Bip01 Neck"},
      {"Bip01 HeadNub", "Bip01 Head"},
      {"Bip01 L Clavicle", "Bip01 Spine1"},
      {"Bip01 L UpperArm", "Bip01 L Clavicle"},
      {"Bip01 L Forearm", "Bip01 L UpperArm"},
      {"Bip01 L Hand", "Bip01 L Forearm"},
      {"Bip01 L Finger0", "Bip01 L Hand"},
      {"Bip01 L Finger0Nub", "Bip01 L Finger0"},
      {"Bip01 R Clavicle", "Bip01 Spine1"},
      {"Bip01 R UpperArm", "Bip01 R Clavicle"},
      {"Bip01 R Forearm", "Bip01 R UpperArm"},
      {"Bip01 R Hand", "Bip01 R Forearm"},
      {"Bip01 R Finger0", "Bip01 R Hand"},
      {"Bip01 R Finger0Nub", "Bip01 R Finger0"},
      {"Bip01 L Thigh", "Bip01 Pelvis"},
      {"Bip01 L Calf", "Bip01 L Thigh"},
      {"Bip01 L Foot", "Bip01 L Calf"},
      {"Bip01 L Toe0", "Bip01 L Foot"},
      {"Bip01 L Toe0Nub", "Bip01 L Toe0"},
      {"Bip01 R Thigh", "Bip01 Pelvis"},
      {"Bip01 R Calf", "Bip01 R Thigh"},
      {"Bip01 R Foot", "Bip01 R Calf"},
      {"Bip01 R Toe0", "Bip01 R Foot"},
      {"Bip01 R Toe0Nub", "Bip01 R Toe0"},
  };
  ASSERT_EQ(s.jointCount(), static_cast<int>(golden.size()));
  for (int j = 0; j < s.jointCount(); ++j) {
    EXPECT_EQ(s.name(j), golden[j].first);
    EXPECT_EQ(s.parent(j) < 0 ? "" : s.name(s.parent(j)), golden[j].second) << golden[j].first;
  }
}

TEST(Biped, ElbowAndKneeAreOneDofHinges) {
  const Skeleton s = makeBiped();
  for (const char* name : {"Bip01 L Forearm", "Bip01 R Forearm", "Bip01 L Calf", "Bip01 R Calf"}) {
    const int j = s.find(name);
    ASSERT_EQ(s.dofs(j).size(), 1u) << name;
    EXPECT_EQ(s.dofs(j)[0].name, "flexion");
    EXPECT_NEAR(s.dofs(j)[0].min_radians, 0.0f, 1e-7f);
    EXPECT_NEAR(s.dofs(j)[0].max_radians, glm::radians(150.0f), 1e-6f);
  }
  EXPECT_EQ(s.dofs(s.find("Bip01 L UpperArm")).size(), 3u);
  EXPECT_EQ(s.dofs(s.find("Bip01 HeadNub")).size(), 0u);
}

TEST(Biped, ProportionsFollowTheTableAndScaleWithHeight) {
  for (const float H : {1.75f, 1.2f, 2.1f}) {
    BipedOptions o;
    o.height = H;
    const Skeleton s = makeBiped(o);
    const float tol = 1e-5f * H;
    auto pos = [&](const char* n) { return restPosition(s, n); };
    EXPECT_NEAR(pos("Bip01 L UpperArm").y, kShoulderHeight * H, tol);
    EXPECT_NEAR(pos("Bip01 L Thigh").y, kHipHeight * H, tol);
    EXPECT_NEAR(pos("Bip01 L Calf").y, kKneeHeight * H, tol);
    EXPECT_NEAR(pos("Bip01 L Foot").y, kAnkleHeight * H, tol);
    EXPECT_NEAR(glm::distance(pos("Bip01 L UpperArm"), pos("Bip01 L Forearm")), kUpperArm * H, tol);
    EXPECT_NEAR(glm::distance(pos("Bip01 R Forearm"), pos("Bip01 R Hand")), kForearm * H, tol);
    EXPECT_NEAR(glm::distance(pos("Bip01 L Hand"), pos("Bip01 L Finger0Nub")), kHand * H, tol);
    EXPECT_NEAR(glm::distance(pos("Bip01 L UpperArm"), pos("Bip01 R UpperArm")), kShoulderWidth * H, tol);
    EXPECT_NEAR(glm::distance(pos("Bip01 L Thigh"), pos("Bip01 R Thigh")), kHipWidth * H, tol);
    EXPECT_NEAR(pos("Bip01 HeadNub").y, H, tol);
    // Foot length: heel (back of the foot box) to the toe tip.
    const int foot = s.find("Bip01 L Foot");
    const float heel = pos("Bip01 L Foot").z + s.box(foot)->center.z - s.box(foot)->half_extents.z;
    EXPECT_NEAR(pos("Bip01 L Toe0Nub").z - heel, kFootLength * H, tol);
    // Character's left is +X; the feet stand on the floor.
    EXPECT_GT(pos("Bip01 L Hand").x, 0.0f);
    EXPECT_LT(pos("Bip01 R Hand").x, 0.0f);
    EXPECT_NEAR(pos("Bip01 L Foot").y + s.box(foot)->center.y - s.box(foot)->half_extents.y, 0.0f, tol);
  }
  // Every position scales linearly with the height.
  BipedOptions tall;
  tall.height = 2.0f;
  BipedOptions small;
  small.height = 1.0f;
  const Skeleton a = makeBiped(tall), b = makeBiped(small);
  const Pose pa(a), pb(b);
  for (int j = 0; j < a.jointCount(); ++j) {
    const glm::vec3 d = pa.world[j].translation - 2.0f * pb.world[j].translation;
    EXPECT_LT(glm::length(d), 1e-5f) << a.name(j);
  }
}

TEST(Biped, LeftAndRightMirror) {
  const Skeleton s = makeBiped();
  const Pose pose(s);
  for (int j = 0; j < s.jointCount(); ++j) {
    const std::string& n = s.name(j);
    const auto at = n.find(" L ");
    if (at == std::string::npos) continue;
    const int mirror = s.find(n.substr(0, at) + " R " + n.substr(at + 3));
    ASSERT_GE(mirror, 0) << n;
    const glm::vec3 p = pose.world[j].translation, q = pose.world[mirror].translation;
    EXPECT_NEAR(p.x, -q.x, 1e-6f) << n;
    EXPECT_NEAR(p.y, q.y, 1e-6f) << n;
    EXPECT_NEAR(p.z, q.z, 1e-6f) << n;
  }
}

TEST(Biped, StructureOptionsChangeTheHierarchy) {
  BipedOptions o;
  o.spine_links = 4;
  o.neck_links = 2;
  o.fingers = 5;
  o.finger_links = 3;
  o.toes = 0;
  o.root_name = "Bip001";
  const Skeleton s = makeBiped(o);
  for (const char* n : {"Bip001 Spine", "Bip001 Spine1", "Bip001 Spine2", "Bip001 Spine3", "Bip001 Neck", "Bip001 Neck1",
                        "Bip001 L Finger0", "Bip001 L Finger01", "Bip001 L Finger02", "Bip001 L Finger0Nub",
                        "Bip001 R Finger4", "Bip001 R Finger42", "Bip001 R Finger4Nub"}) {
    EXPECT_GE(s.find(n), 0) << n;
  }
  EXPECT_EQ(s.parent(s.find("Bip001 L Clavicle")), s.find("Bip001 Spine3"));
  EXPECT_EQ(s.parent(s.find("Bip001 Head")), s.find("Bip001 Neck1"));
  EXPECT_EQ(s.find("Bip001 L Toe0"), -1);
  EXPECT_EQ(s.find("Bip01"), -1);
  for (int j = 0; j < s.jointCount(); ++j) EXPECT_EQ(s.name(j).rfind("Bip001", 0), 0u) << s.name(j);
  // 7 trunk joints + 2 spine + 1 neck more than default; 5 fingers x (3 links + nub) per hand.
  EXPECT_EQ(s.jointCount(), 1 + 1 + 4 + 2 + 2 + 2 * (4 + 5 * 4) + 2 * 3);

  BipedOptions toes;
  toes.toes = 3;
  toes.toe_links = 2;
  const Skeleton t = makeBiped(toes);
  EXPECT_GE(t.find("Bip01 L Toe2"), 0);
  EXPECT_GE(t.find("Bip01 L Toe21"), 0);
  EXPECT_GE(t.find("Bip01 R Toe2Nub"), 0);
  // Toe0 is the big toe, nearest the midline.
  const Pose pose(t);
  EXPECT_LT(pose.world[t.find("Bip01 L Toe0")].translation.x, pose.world[t.find("Bip01 L Toe2")].translation.x);
}

TEST(Biped, EveryBoneButTheEndNodesCarriesABox) {
  const Skeleton s = makeBiped();
  for (int j = 0; j < s.jointCount(); ++j) {
    const bool nub = s.name(j).find("Nub") != std::string::npos;
    EXPECT_EQ(s.box(j).has_value(), !nub && j != 0) << s.name(j);
  }
}

TEST(Biped, ProportionsChangeTheSegments) {
  BipedOptions o;
  o.height = 1.6f;
  o.proportions.upper_arm = 0.2f;
  o.proportions.hip_height = 0.56f;
  const Skeleton s = makeBiped(o);
  const Pose pose(s);
  EXPECT_NEAR(glm::distance(pose.world[s.find("Bip01 L UpperArm")].translation, pose.world[s.find("Bip01 L Forearm")].translation),
              0.2f * 1.6f, 1e-5f);
  EXPECT_NEAR(pose.world[s.find("Bip01 R Thigh")].translation.y, 0.56f * 1.6f, 1e-5f);
  BipedOptions bad;
  bad.proportions.knee_height = 0.6f;  // above the hips
  EXPECT_THROW(makeBiped(bad), std::invalid_argument);
}

TEST(Biped, InvalidOptionsNameTheOptionValueAndRange) {
  auto message = [](BipedOptions o) {
    try {
      makeBiped(o);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  BipedOptions o;
  o.height = 0.0f;
  EXPECT_EQ(message(o), "height: expected metres in (0, 3], got 0.000000");
  o = {};
  o.height = 3.5f;
  EXPECT_NE(message(o).find("(0, 3]"), std::string::npos);
  o = {};
  o.spine_links = 5;
  EXPECT_EQ(message(o), "spine_links: expected 1 to 4, got 5");
  o = {};
  o.fingers = -1;
  EXPECT_EQ(message(o), "fingers: expected 0 to 5, got -1");
  o = {};
  o.root_name = "Bip 01";
  EXPECT_NE(message(o).find("root_name"), std::string::npos);
}

}  // namespace
}  // namespace kine
