// The tabular action-value function Q(s, a) and the paper's update rule. Dense: float32 for
// every state (fk6: about 2.1 million states x 12 actions = 100 MB). Sparse: rows only for the
// states written so far, in an open-addressing hash map (fk6 learns in a few MB); a row never
// written reads as the initial value, so both give the same values, choices and hash.
// kAuto picks sparse above kSparseAboveBytes; a dense table holds at most kMaxDenseStates. The learner only writes the table; the
// exploration policy only reads it.
#pragma once

#include <cstdint>
#include <string_view>
#include <vector>

#include "learn/state_space.h"

namespace kine::learn {

enum class TableKind { kAuto, kDense, kSparse };
const char* tableKindName(TableKind kind);
// Throws std::invalid_argument("table: expected dense, sparse or auto, got 'X'").
TableKind parseTableKind(std::string_view name);
inline constexpr std::size_t kSparseAboveBytes = std::size_t{64} << 20;  // a dense table above 64 MB goes sparse
inline constexpr StateIndex kMaxDenseStates = (StateIndex{1} << 31) - 1;

class QTable {
 public:
  // Throws std::invalid_argument for counts below 1, or a dense table of more than
  // kMaxDenseStates states.
  QTable(StateIndex states, int actions, float initial = 0.0f, TableKind kind = TableKind::kDense);

  StateIndex stateCount() const { return states_; }
  int actionCount() const { return actions_; }
  bool sparse() const { return sparse_; }
  float value(StateIndex s, int a) const { return row(s)[a]; }
  // The value to write; a sparse table makes the state's row on first write (amortised: the
  // storage doubles when full, so a long run allocates a few dozen times in all). Read
  // through a const table: this one makes rows.
  float& value(StateIndex s, int a) { return writableRow(s)[a]; }
  const float* row(StateIndex s) const {
    if (!sparse_) return values_.data() + static_cast<std::size_t>(s) * actions_;
    const std::int64_t r = find(s);
    return r < 0 ? initial_row_.data() : values_.data() + static_cast<std::size_t>(r) * actions_;
  }
  float maxValue(StateIndex s) const;
  // Memory held by the values (and the sparse index).
  std::size_t bytes() const;
  // States with a row (sparse), or every state (dense).
  std::size_t rowCount() const { return sparse_ ? rows_ : static_cast<std::size_t>(states_); }
  // FNV-1a over (state, row) for every row that differs from the initial values, in state
  // order: equal values, equal hashes, dense or sparse; a sparse table costs its rows only.
  std::uint64_t hash() const;

 private:
  float* writableRow(StateIndex s);
  std::int64_t find(StateIndex s) const;  // the row of state s, -1 when it has none
  void grow();

  StateIndex states_;
  int actions_;
  bool sparse_ = false;
  std::vector<float> values_;       // dense: states x actions; sparse: rows x actions
  std::vector<float> initial_row_;  // what a row never written holds
  std::vector<StateIndex> keys_;    // sparse: open addressing, key state (or -1)
  std::vector<std::int64_t> slots_; // sparse: its row
  std::size_t rows_ = 0;
};

// Deterministic Q-learning (the paper's equation 2) when alpha = 1:
//   Q(s, a) <- r + gamma * max_a' Q(s', a')      (no bootstrap from a terminal s')
// and the stochastic form Q <- Q + alpha (target - Q) for 0 < alpha < 1. No allocation
// (dense; sparse: amortised, see value()).
void updateQ(QTable& q, StateIndex s, int a, float reward, StateIndex next, bool terminal, float gamma, float alpha = 1.0f);

}  // namespace kine::learn
