#include "learn/exploration.h"

namespace kine::learn {

int greedyAction(const QTable& q, StateIndex s, std::mt19937_64* rng) {
  const float* r = q.row(s);
  int best = 0, ties = 1;
  for (int a = 1; a < q.actionCount(); ++a) {
    if (r[a] > r[best]) {
      best = a;
      ties = 1;
    } else if (r[a] == r[best] && rng) {
      // Reservoir choice among the tied maxima: each kept with probability 1 / ties.
      ++ties;
      if (std::uniform_int_distribution<int>(0, ties - 1)(*rng) == 0) best = a;
    }
  }
  return best;
}

int selectAction(const QTable& q, StateIndex s, double epsilon, std::mt19937_64& rng) {
  if (epsilon > 0.0 && std::uniform_real_distribution<double>(0.0, 1.0)(rng) < epsilon) {
    return std::uniform_int_distribution<int>(0, q.actionCount() - 1)(rng);
  }
  return greedyAction(q, s, &rng);
}

}  // namespace kine::learn
