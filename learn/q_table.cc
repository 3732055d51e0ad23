#include "learn/q_table.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>

namespace kine::learn {

QTable::QTable(int states, int actions, float initial) : states_(states), actions_(actions) {
  if (states <= 0 || actions <= 0) {
    throw std::invalid_argument("Q table: expected positive state and action counts, got " + std::to_string(states) +
                                " x " + std::to_string(actions));
  }
  values_.assign(static_cast<std::size_t>(states) * actions, initial);
}

float QTable::maxValue(int s) const {
  const float* r = row(s);
  return *std::max_element(r, r + actions_);
}

std::uint64_t QTable::hash() const {
  std::uint64_t h = 1469598103934665603ull;
  const unsigned char* p = reinterpret_cast<const unsigned char*>(values_.data());
  for (std::size_t i = 0; i < bytes(); ++i) {
    h ^= p[i];
    h *= 1099511628211ull;
  }
  return h;
}

void updateQ(QTable& q, int s, int a, float reward, int next, bool terminal, float gamma, float alpha) {
  const float target = reward + (terminal ? 0.0f : gamma * q.maxValue(next));
  float& v = q.value(s, a);
  v = alpha >= 1.0f ? target : v + alpha * (target - v);
}

}  // namespace kine::learn
