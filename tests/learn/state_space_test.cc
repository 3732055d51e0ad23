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

// 64-bit indices: a space past 2^31 packs and unpacks exactly; one of 2^62 or more is refused
// (a memo's (state, event) index, twice the states, must fit in 63 bits).
TEST(StateSpace, IndicesPast2To31AndTheLimitAt2To62) {
  std::vector<Dimension> dims;
  for (int d = 0; d < 10; ++d) dims.push_back(Dimension{"d" + std::to_string(d), DimensionKind::kJoint, 16, true, 0, 20});
  const StateSpace s(dims);  // 16^10 = 2^40
  EXPECT_EQ(s.size(), StateIndex{1} << 40);
  std::vector<int> coords{15, 0, 7, 3, 14, 1, 9, 2, 13, 11}, back(10);
  StateIndex expected = 0;
  for (int d = 9; d >= 0; --d) expected = expected * 16 + coords[d];
  EXPECT_EQ(s.pack(coords), expected);
  s.unpack(expected, back);
  EXPECT_EQ(back, coords);
  EXPECT_EQ(s.coordinate(expected, 9), 11);
  EXPECT_EQ(s.coordinate(s.moved(expected, 9, -1), 9), 10);
  EXPECT_TRUE(s.forbidden(expected));       // 15 is past the top of d0
  coords[0] = 14;
  coords[1] = 1;
  EXPECT_FALSE(s.forbidden(s.pack(coords)));
  // 3 x 4^30 = 0.75 x 2^62 is allowed; 4^31 = 2^62 is not.
  std::vector<Dimension> big(30, Dimension{"x", DimensionKind::kWalk, 4, false, 0, 1});
  big.push_back(Dimension{"y", DimensionKind::kWalk, 3, false, 0, 1});
  EXPECT_EQ(StateSpace(big).size(), 3 * (StateIndex{1} << 60));
  big.back().count = 4;
  EXPECT_THROW(StateSpace{big}, std::invalid_argument);
}

}  // namespace
}  // namespace kine::learn
