#include "formats/action_json.h"

#include <gtest/gtest.h>

namespace kine::formats {
namespace {

struct Learned {
  BipedOptions character;
  DoorSceneOptions scene;
  learn::TrainingOptions training;
  learn::DoorTask task{makeBiped(), learn::DoorTaskOptions{}, DoorSceneOptions{}};
  learn::TrainingResult result = learn::train(task, training);
  nlohmann::ordered_json json() const { return actionToJson({&task, &character, &scene, &training, &result, 1, 5}); }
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

}  // namespace
}  // namespace kine::formats
