// The tabular action-value function Q(s, a), dense float32 (fk6: about 2.1 million states x
// 12 actions = 100 MB), and the paper's update rule. The learner only writes the table; the
// exploration policy only reads it.
#pragma once

#include <cstdint>
#include <vector>

namespace kine::learn {

class QTable {
 public:
  QTable(int states, int actions, float initial = 0.0f);

  int stateCount() const { return states_; }
  int actionCount() const { return actions_; }
  float value(int s, int a) const { return values_[static_cast<std::size_t>(s) * actions_ + a]; }
  float& value(int s, int a) { return values_[static_cast<std::size_t>(s) * actions_ + a]; }
  const float* row(int s) const { return values_.data() + static_cast<std::size_t>(s) * actions_; }
  float maxValue(int s) const;
  std::size_t bytes() const { return values_.size() * sizeof(float); }
  // FNV-1a over the table's bytes: equal tables, equal hashes (determinism tests).
  std::uint64_t hash() const;

 private:
  int states_, actions_;
  std::vector<float> values_;
};

// Deterministic Q-learning (the paper's equation 2) when alpha = 1:
//   Q(s, a) <- r + gamma * max_a' Q(s', a')      (no bootstrap from a terminal s')
// and the stochastic form Q <- Q + alpha (target - Q) for 0 < alpha < 1. No allocation.
void updateQ(QTable& q, int s, int a, float reward, int next, bool terminal, float gamma, float alpha = 1.0f);

}  // namespace kine::learn
