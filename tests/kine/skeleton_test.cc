#include "kine/skeleton.h"

#include <gtest/gtest.h>

namespace kine {
namespace {

RawSkeleton threeJoints() {
  RawSkeleton raw;
  raw.joints.push_back({"root", -1, {0, 1, 0}, {1, 0, 0, 0}, {}, std::nullopt});
  raw.joints.push_back({"a", 0, {1, 0, 0}, {1, 0, 0, 0}, {{"bend", {0, 0, 1}, -90, 90}}, std::nullopt});
  raw.joints.push_back({"b", 1, {1, 0, 0}, {1, 0, 0, 0}, {}, std::nullopt});
  return raw;
}

void expectRejected(const RawSkeleton& raw, const std::string& fragment) {
  try {
    buildSkeleton(raw);
    ADD_FAILURE() << "accepted a skeleton that should fail with '" << fragment << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(Skeleton, BuildsAndAnswersQueries) {
  const Skeleton s = buildSkeleton(threeJoints());
  EXPECT_EQ(s.jointCount(), 3);
  EXPECT_EQ(s.find("a"), 1);
  EXPECT_EQ(s.find("missing"), -1);
  EXPECT_EQ(s.parent(2), 1);
  EXPECT_EQ(s.dofCount(), 1);
  EXPECT_EQ(s.firstDof(1), 0);
  EXPECT_EQ(s.firstDof(2), 1);
  ASSERT_EQ(s.dofs(1).size(), 1u);
  EXPECT_NEAR(s.dofs(1)[0].max_radians, 1.5707963f, 1e-6f);
  EXPECT_EQ(s.children(0), std::vector<int>{1});
}

TEST(Skeleton, RejectsInvalidDescriptions) {
  expectRejected(RawSkeleton{}, "at least one joint");
  RawSkeleton r = threeJoints();
  r.joints[2].parent = 2;
  expectRejected(r, "'b': expected a parent among the earlier joints");
  r = threeJoints();
  r.joints[0].parent = 0;
  expectRejected(r, "expected the first joint to be the root");
  r = threeJoints();
  r.joints[2].name = "a";
  expectRejected(r, "unique name");
  r = threeJoints();
  r.joints[1].offset.x = NAN;
  expectRejected(r, "finite offset");
  r = threeJoints();
  r.joints[1].dofs[0].min_degrees = 100;
  expectRejected(r, "min <= max");
  r = threeJoints();
  r.joints[1].dofs[0].axis = {0, 0, 2};
  expectRejected(r, "unit axis");
  r = threeJoints();
  r.joints[1].rest_rotation = glm::quat(2, 0, 0, 0);
  expectRejected(r, "unit rest rotation");
  r = threeJoints();
  Obb bad;
  bad.half_extents = {-1, 1, 1};
  r.joints[1].box = bad;
  expectRejected(r, "non-negative half extents");
}

}  // namespace
}  // namespace kine
