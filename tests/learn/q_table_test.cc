// The update rule on hand-computed values, the exploration policy, and Q-learning on a tiny
// chain MDP whose optimal values are known in closed form.
#include "learn/q_table.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "learn/exploration.h"

namespace kine::learn {
namespace {

TEST(QUpdate, DeterministicRuleMatchesHandValues) {
  QTable q(3, 2);
  q.value(1, 0) = 2.0f;
  q.value(1, 1) = -4.0f;
  updateQ(q, 0, 1, 0.5f, 1, false, 0.95f);
  EXPECT_FLOAT_EQ(q.value(0, 1), 0.5f + 0.95f * 2.0f);  // r + gamma * max Q(s')
  updateQ(q, 0, 0, -1.0f, 1, true, 0.95f);
  EXPECT_FLOAT_EQ(q.value(0, 0), -1.0f);  // terminal: no bootstrap
  // The deterministic rule overwrites: an earlier value does not matter.
  q.value(2, 0) = 7.0f;
  updateQ(q, 2, 0, 0.0f, 1, false, 0.5f);
  EXPECT_FLOAT_EQ(q.value(2, 0), 1.0f);
  // The stochastic form moves alpha of the way.
  q.value(2, 1) = 1.0f;
  updateQ(q, 2, 1, 0.4f, 1, false, 1.0f, 0.5f);
  EXPECT_FLOAT_EQ(q.value(2, 1), 1.0f + 0.5f * ((0.4f + 2.0f) - 1.0f));
}

TEST(QTable, HashFollowsContents) {
  QTable a(10, 4), b(10, 4);
  EXPECT_EQ(a.hash(), b.hash());
  a.value(3, 2) = 0.25f;
  EXPECT_NE(a.hash(), b.hash());
  b.value(3, 2) = 0.25f;
  EXPECT_EQ(a.hash(), b.hash());
  EXPECT_EQ(a.bytes(), 160u);
  EXPECT_THROW(QTable(0, 4), std::invalid_argument);
}

TEST(Exploration, GreedyBreaksTiesUniformlyOrTowardTheLowestIndex) {
  QTable q(1, 4);
  q.value(0, 0) = -1.0f;
  q.value(0, 1) = 0.5f;
  q.value(0, 2) = 0.5f;
  q.value(0, 3) = 0.5f;
  EXPECT_EQ(greedyAction(q, 0, nullptr), 1);
  std::mt19937_64 rng(1);
  int counts[4] = {0, 0, 0, 0};
  const int n = 30000;
  for (int i = 0; i < n; ++i) ++counts[greedyAction(q, 0, &rng)];
  EXPECT_EQ(counts[0], 0);
  for (int a = 1; a < 4; ++a) EXPECT_NEAR(counts[a], n / 3, n / 30) << "action " << a;
  // epsilon = 1: every action, uniformly.
  int all[4] = {0, 0, 0, 0};
  for (int i = 0; i < n; ++i) ++all[selectAction(q, 0, 1.0, rng)];
  for (int a = 0; a < 4; ++a) EXPECT_NEAR(all[a], n / 4, n / 40) << "action " << a;
}

TEST(Exploration, EpsilonDecaysFromStartTowardEnd) {
  EpsilonGreedy e{0.4, 0.1, 50.0};
  EXPECT_DOUBLE_EQ(e.at(0), 0.4);
  EXPECT_NEAR(e.at(50), 0.1 + 0.3 / std::exp(1.0), 1e-12);
  EXPECT_NEAR(e.at(100000), 0.1, 1e-12);
}

// A corridor of 8 cells: action 1 moves right, action 0 left; leaving on the left is
// illegal (-1), reaching cell 7 pays +1. Optimal values: Q(s, right) = gamma^(6 - s).
TEST(QLearning, ConvergesOnATinyChainToTheKnownOptimum) {
  const int cells = 8;
  const float gamma = 0.95f;
  QTable q(cells, 2);
  std::mt19937_64 rng(3);
  const EpsilonGreedy exploration{0.5, 0.05, 50.0};
  for (int epoch = 0; epoch < 2000; ++epoch) {
    int s = 0;
    for (int k = 0; k < 100; ++k) {
      const int a = selectAction(q, s, exploration.at(epoch), rng);
      const int next = s + (a == 1 ? 1 : -1);
      const bool illegal = next < 0, goal = next == cells - 1;
      updateQ(q, s, a, illegal ? -1.0f : goal ? 1.0f : 0.0f, illegal ? s : next, illegal || goal, gamma);
      if (illegal || goal) break;
      s = next;
    }
  }
  for (int s = 0; s < cells - 1; ++s) {
    EXPECT_NEAR(q.value(s, 1), std::pow(gamma, cells - 2 - s), 1e-6) << "cell " << s;
    EXPECT_EQ(greedyAction(q, s, nullptr), 1) << "cell " << s;
  }
  EXPECT_FLOAT_EQ(q.value(0, 0), -1.0f);
  for (int s = 1; s < cells - 1; ++s) EXPECT_NEAR(q.value(s, 0), std::pow(gamma, cells - s), 1e-6) << "cell " << s;
}

}  // namespace
}  // namespace kine::learn

namespace kine::learn {
namespace {

// A sparse table is the dense one stored differently: the same random updates give the same
// values, maxima and hash, with rows only for the states written.
TEST(QTable, SparseHoldsWhatDenseHoldsInLessMemory) {
  const int states = 100000, actions = 6;
  QTable dense(states, actions, 0.25f, TableKind::kDense), sparse(states, actions, 0.25f, TableKind::kSparse);
  EXPECT_FALSE(dense.sparse());
  EXPECT_TRUE(sparse.sparse());
  std::mt19937_64 rng(9);
  std::uniform_int_distribution<int> state(0, 2999), action(0, actions - 1);  // 3,000 of the 100,000 states
  for (int k = 0; k < 20000; ++k) {
    const int s = state(rng) * 33, a = action(rng), next = state(rng) * 33;
    const float reward = (k % 7 == 0) ? -1.0f : 0.0f;
    updateQ(dense, s, a, reward, next, k % 11 == 0, 0.95f, 0.5f);
    updateQ(sparse, s, a, reward, next, k % 11 == 0, 0.95f, 0.5f);
  }
  const QTable& d = dense;
  const QTable& sp = sparse;  // reading through a const table never makes a row
  for (int s = 0; s < states; s += 11) {
    for (int a = 0; a < actions; ++a) ASSERT_EQ(d.value(s, a), sp.value(s, a)) << s << " " << a;
    EXPECT_EQ(d.maxValue(s), sp.maxValue(s));
    EXPECT_EQ(greedyAction(d, s, nullptr), greedyAction(sp, s, nullptr));
  }
  EXPECT_EQ(dense.hash(), sparse.hash());
  EXPECT_LE(sparse.rowCount(), 3000u);
  EXPECT_LT(sparse.bytes(), dense.bytes() / 10);
  // Reading a state never written neither makes a row nor differs from the initial value.
  const std::size_t rows = sparse.rowCount();
  EXPECT_EQ(sp.value(1, 0), 0.25f);
  EXPECT_EQ(sparse.rowCount(), rows);
}

TEST(QTable, AutoGoesSparseAboveTheThresholdAndKindsParse) {
  EXPECT_FALSE(QTable(1000, 8, 0.0f, TableKind::kAuto).sparse());
  EXPECT_TRUE(QTable(3'000'000, 12, 0.0f, TableKind::kAuto).sparse());  // 144 MB dense
  EXPECT_EQ(parseTableKind("sparse"), TableKind::kSparse);
  EXPECT_EQ(std::string(tableKindName(TableKind::kAuto)), "auto");
  EXPECT_THROW(parseTableKind("hash"), std::invalid_argument);
}

// Two arms under fk6: 4.5 x 10^11 states. Sparse keys past 2^31 stay apart (a 32-bit key
// would fold s and s + 2^32 together); auto goes sparse; dense is refused, not attempted.
TEST(QTable, SparseKeysPast2To31) {
  const StateIndex states = 446'054'400'000;
  QTable q(states, 22, 0.0f, TableKind::kAuto);
  ASSERT_TRUE(q.sparse());
  const StateIndex low = 12345, high = low + (StateIndex{1} << 32), last = states - 1;
  q.value(low, 3) = 1.0f;
  q.value(high, 3) = 2.0f;
  q.value(last, 21) = 3.0f;
  const QTable& r = q;
  EXPECT_EQ(r.value(low, 3), 1.0f);
  EXPECT_EQ(r.value(high, 3), 2.0f);
  EXPECT_EQ(r.value(last, 21), 3.0f);
  EXPECT_EQ(r.value(high + 1, 3), 0.0f);
  EXPECT_EQ(q.rowCount(), 3u);
  EXPECT_EQ(greedyAction(r, last, nullptr), 21);
  // The hash: of the rows written only, and it sees each of them.
  const std::uint64_t h = q.hash();
  q.value(high, 3) = 2.5f;
  EXPECT_NE(q.hash(), h);
  EXPECT_THROW(QTable(states, 22, 0.0f, TableKind::kDense), std::invalid_argument);
  EXPECT_THROW(QTable(kMaxDenseStates + 1, 1, 0.0f, TableKind::kDense), std::invalid_argument);
}

}  // namespace
}  // namespace kine::learn
