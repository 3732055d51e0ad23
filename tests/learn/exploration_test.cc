// learn/exploration: epsilon-greedy over the Q table. The epsilon schedule against its
// closed form; choices against counts over many seeded draws.
#include "learn/exploration.h"

#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace kine::learn {
namespace {

TEST(Exploration, EpsilonDecaysFromStartTowardEnd) {
  const EpsilonGreedy e{0.3, 0.05, 50.0};
  EXPECT_DOUBLE_EQ(e.at(0), 0.3);
  EXPECT_NEAR(e.at(50), 0.05 + 0.25 * std::exp(-1.0), 1e-12);
  EXPECT_NEAR(e.at(5000), 0.05, 1e-12);
  for (int k = 1; k < 500; ++k) EXPECT_LT(e.at(k), e.at(k - 1));
}

TEST(Exploration, GreedyTakesTheBestAndBreaksTiesTowardTheLowestWithoutARandomSource) {
  QTable q(4, 5);
  q.value(1, 3) = 0.5f;
  q.value(2, 1) = -1.0f;
  EXPECT_EQ(greedyAction(q, 0, nullptr), 0);  // all zero: the first
  EXPECT_EQ(greedyAction(q, 1, nullptr), 3);
  EXPECT_EQ(greedyAction(q, 2, nullptr), 0);  // a known-bad action is never the greedy one
  q.value(3, 2) = 0.25f;
  q.value(3, 4) = 0.25f;
  EXPECT_EQ(greedyAction(q, 3, nullptr), 2);
}

TEST(Exploration, RandomTiesAreUniformOverTheTiedActionsOnly) {
  QTable q(1, 6);
  q.value(0, 1) = 0.7f;
  q.value(0, 4) = 0.7f;
  q.value(0, 5) = 0.7f;
  std::mt19937_64 rng(7);
  std::vector<int> count(6, 0);
  const int n = 30000;
  for (int k = 0; k < n; ++k) ++count[greedyAction(q, 0, &rng)];
  EXPECT_EQ(count[0] + count[2] + count[3], 0);
  for (int a : {1, 4, 5}) EXPECT_NEAR(count[a], n / 3.0, 5.0 * std::sqrt(n * (1.0 / 3) * (2.0 / 3)));  // 5 sigma
}

TEST(Exploration, EpsilonZeroIsGreedyAndEpsilonOneIsUniform) {
  QTable q(1, 4);
  q.value(0, 2) = 1.0f;
  std::mt19937_64 rng(11);
  for (int k = 0; k < 1000; ++k) ASSERT_EQ(selectAction(q, 0, 0.0, rng), 2);
  std::vector<int> count(4, 0);
  const int n = 40000;
  for (int k = 0; k < n; ++k) ++count[selectAction(q, 0, 1.0, rng)];
  for (int a = 0; a < 4; ++a) EXPECT_NEAR(count[a], n / 4.0, 5.0 * std::sqrt(n * 0.25 * 0.75)) << a;
  // epsilon 0.2 over 4 actions: the greedy one with probability 0.8 + 0.2 / 4.
  std::fill(count.begin(), count.end(), 0);
  for (int k = 0; k < n; ++k) ++count[selectAction(q, 0, 0.2, rng)];
  EXPECT_NEAR(count[2], n * 0.85, 5.0 * std::sqrt(n * 0.85 * 0.15));
}

TEST(Exploration, TheSameSeedGivesTheSameChoices) {
  QTable q(1, 8);
  std::mt19937_64 a(3), b(3);
  for (int k = 0; k < 200; ++k) ASSERT_EQ(selectAction(q, 0, 0.5, a), selectAction(q, 0, 0.5, b));
}

}  // namespace
}  // namespace kine::learn
