// The state memo: dense and sparse read back what was written, against a std::map oracle,
// for indices past 2^31 and through the sparse map's growth.
#include "learn/state_memo.h"

#include <map>
#include <random>

#include <gtest/gtest.h>

namespace kine::learn {
namespace {

void expectMatchesOracle(StateMemo& memo, StateIndex size, std::uint64_t seed, int writes) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<StateIndex> any(0, size - 1);
  std::uniform_int_distribution<int> outcome(1, 5);
  std::map<StateIndex, Outcome> oracle;
  std::vector<StateIndex> written;
  for (int k = 0; k < writes; ++k) {
    // Mostly new indices, some rewritten.
    const StateIndex i = !written.empty() && k % 5 == 0 ? written[static_cast<std::size_t>(k) % written.size()] : any(rng);
    const Outcome o = static_cast<Outcome>(outcome(rng));
    memo.set(i, o);
    oracle[i] = o;
    written.push_back(i);
  }
  for (const auto& [i, o] : oracle) ASSERT_EQ(memo.get(i), o) << "index " << i << ", seed " << seed;
  for (int k = 0; k < 1000; ++k) {
    const StateIndex i = any(rng);
    const auto it = oracle.find(i);
    ASSERT_EQ(memo.get(i), it == oracle.end() ? Outcome::kUnknown : it->second) << "index " << i << ", seed " << seed;
  }
  if (memo.sparse()) {
    EXPECT_EQ(memo.entries(), oracle.size());
  }
}

TEST(StateMemo, DenseUpToTheThresholdSparseAbove) {
  EXPECT_FALSE(StateMemo(kDenseMemoMaxIndices).sparse());
  EXPECT_TRUE(StateMemo(kDenseMemoMaxIndices + 1).sparse());
  EXPECT_THROW(StateMemo(-1), std::invalid_argument);
}

TEST(StateMemo, DenseReadsBackWhatWasWritten) {
  StateMemo memo(100000);
  expectMatchesOracle(memo, 100000, 3, 20000);
}

TEST(StateMemo, SparseReadsBackWhatWasWrittenPast2To31) {
  const StateIndex size = StateIndex{1} << 40;
  StateMemo memo(size);
  ASSERT_TRUE(memo.sparse());
  EXPECT_EQ(memo.get(size - 1), Outcome::kUnknown);
  const std::size_t before = memo.bytes();
  expectMatchesOracle(memo, size, 4, 50000);  // 50,000 entries: the map grows from 4096 slots several times
  EXPECT_GT(memo.bytes(), before);
  // Memory follows the entries, not the nominal size: at most 4 slots of 9 bytes per entry.
  EXPECT_LE(memo.bytes(), memo.entries() * 4 * 9);
  // The largest index a task asks for: the last state, event 1, of a space of 2^62 - 1 states.
  const StateIndex states = (StateIndex{1} << 62) - 1;
  StateMemo huge(2 * states);
  huge.set(2 * states - 1, Outcome::kGoal);
  EXPECT_EQ(huge.get(2 * states - 1), Outcome::kGoal);
  EXPECT_EQ(huge.get(0), Outcome::kUnknown);
}

}  // namespace
}  // namespace kine::learn
