#include "learn/state_space.h"

#include <gtest/gtest.h>

namespace kine::learn {
namespace {

StateSpace small() {
  Dimension a{"a", DimensionKind::kJoint, 4, true, -20, 20};
  Dimension b{"b", DimensionKind::kWalk, 3, false, 0, 0.35};
  Dimension c{"c", DimensionKind::kJoint, 5, true, -40, 20};
  return StateSpace({a, b, c});
}

TEST(StateSpace, PackAndUnpackAreInverse) {
  const StateSpace s = small();
  EXPECT_EQ(s.size(), 60);
  std::vector<int> coords(3);
  for (int i = 0; i < s.size(); ++i) {
    s.unpack(i, coords);
    EXPECT_EQ(s.pack(coords), i);
    for (int d = 0; d < 3; ++d) EXPECT_EQ(s.coordinate(i, d), coords[d]);
  }
  const int i = s.pack(std::vector<int>{1, 2, 3});
  EXPECT_EQ(s.coordinate(s.moved(i, 2, -1), 2), 2);
  EXPECT_EQ(s.coordinate(s.moved(i, 0, 1), 0), 2);
}

TEST(StateSpace, ForbiddenValuesArePastEachEndOfJointRanges) {
  const StateSpace s = small();
  EXPECT_TRUE(s.forbidden(s.pack(std::vector<int>{0, 1, 2})));
  EXPECT_TRUE(s.forbidden(s.pack(std::vector<int>{1, 1, 4})));
  EXPECT_FALSE(s.forbidden(s.pack(std::vector<int>{1, 0, 1})));  // walk has no forbidden values
  EXPECT_FALSE(s.forbidden(s.pack(std::vector<int>{2, 2, 3})));
  EXPECT_DOUBLE_EQ(s.dimension(0).value(0), -20.0);
  EXPECT_DOUBLE_EQ(s.dimension(0).value(3), 40.0);
  EXPECT_THROW(StateSpace({Dimension{"x", DimensionKind::kJoint, 2, true, 0, 1}}), std::invalid_argument);
}

}  // namespace
}  // namespace kine::learn
