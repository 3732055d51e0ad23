#include "formats/skeleton_json.h"

#include <gtest/gtest.h>

#include "kine/biped.h"

namespace kine::formats {
namespace {

TEST(SkeletonJson, CarriesEveryJointWithParentsOffsetsDofsAndBoxes) {
  const Skeleton s = makeBiped();
  const nlohmann::ordered_json j = skeletonToJson(s, 1.75f);
  EXPECT_DOUBLE_EQ(j["height"].get<double>(), 1.75);
  ASSERT_EQ(j["joints"].size(), static_cast<std::size_t>(s.jointCount()));
  for (int i = 0; i < s.jointCount(); ++i) {
    const auto& joint = j["joints"][i];
    EXPECT_EQ(joint["name"], s.name(i));
    EXPECT_EQ(joint["parent"], s.parent(i));
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(joint["offset"][k].get<double>(), s.restOffset(i)[k], 1e-6);
    EXPECT_EQ(joint["dofs"].size(), s.dofs(i).size());
    EXPECT_EQ(joint["box"].is_null(), !s.box(i).has_value());
  }
  const auto& elbow = j["joints"][s.find("Bip01 L Forearm")];
  EXPECT_EQ(elbow["dofs"][0]["name"], "flexion");
  EXPECT_DOUBLE_EQ(elbow["dofs"][0]["min_degrees"].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(elbow["dofs"][0]["max_degrees"].get<double>(), 150.0);
}

}  // namespace
}  // namespace kine::formats
