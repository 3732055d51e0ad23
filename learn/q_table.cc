#include "learn/q_table.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>

namespace kine::learn {

const char* tableKindName(TableKind k) { return k == TableKind::kAuto ? "auto" : k == TableKind::kDense ? "dense" : "sparse"; }

TableKind parseTableKind(std::string_view name) {
  if (name == "auto") return TableKind::kAuto;
  if (name == "dense") return TableKind::kDense;
  if (name == "sparse") return TableKind::kSparse;
  throw std::invalid_argument("table: expected dense, sparse or auto, got '" + std::string(name) + "'");
}

namespace {
std::size_t slotOf(StateIndex s, std::size_t mask) {
  std::uint64_t h = static_cast<std::uint64_t>(s) * 0x9E3779B97F4A7C15ull;
  return static_cast<std::size_t>(h ^ (h >> 32)) & mask;
}
}  // namespace

QTable::QTable(StateIndex states, int actions, float initial, TableKind kind) : states_(states), actions_(actions) {
  if (states <= 0 || actions <= 0) {
    throw std::invalid_argument("Q table: expected positive state and action counts, got " + std::to_string(states) +
                                " x " + std::to_string(actions));
  }
  const bool fitsDense = states <= kMaxDenseStates;
  if (kind == TableKind::kDense && !fitsDense) {
    throw std::invalid_argument("table: expected sparse or auto for " + std::to_string(states) + " states, got dense (at most " +
                                std::to_string(kMaxDenseStates) + " states)");
  }
  const double denseBytes = static_cast<double>(states) * actions * sizeof(float);
  sparse_ = kind == TableKind::kSparse || (kind == TableKind::kAuto && (!fitsDense || denseBytes > static_cast<double>(kSparseAboveBytes)));
  initial_row_.assign(actions, initial);
  if (!sparse_) {
    values_.assign(static_cast<std::size_t>(states) * actions, initial);
    return;
  }
  keys_.assign(1024, -1);
  slots_.assign(1024, -1);
  values_.reserve(static_cast<std::size_t>(512) * actions);
}

std::int64_t QTable::find(StateIndex s) const {
  const std::size_t mask = keys_.size() - 1;
  for (std::size_t i = slotOf(s, mask);; i = (i + 1) & mask) {
    if (keys_[i] == s) return slots_[i];
    if (keys_[i] < 0) return -1;
  }
}

void QTable::grow() {
  const std::size_t capacity = keys_.size() * 2, mask = capacity - 1;
  std::vector<StateIndex> keys(capacity, -1);
  std::vector<std::int64_t> slots(capacity, -1);
  for (std::size_t i = 0; i < keys_.size(); ++i) {
    if (keys_[i] < 0) continue;
    std::size_t j = slotOf(keys_[i], mask);
    while (keys[j] >= 0) j = (j + 1) & mask;
    keys[j] = keys_[i];
    slots[j] = slots_[i];
  }
  keys_.swap(keys);
  slots_.swap(slots);
}

float* QTable::writableRow(StateIndex s) {
  if (!sparse_) return values_.data() + static_cast<std::size_t>(s) * actions_;
  const std::int64_t r = find(s);
  if (r >= 0) return values_.data() + static_cast<std::size_t>(r) * actions_;
  if (2 * (rows_ + 1) > keys_.size()) grow();  // at most half full: probes stay short
  const std::size_t mask = keys_.size() - 1;
  std::size_t i = slotOf(s, mask);
  while (keys_[i] >= 0) i = (i + 1) & mask;
  keys_[i] = s;
  slots_[i] = static_cast<std::int64_t>(rows_);
  values_.insert(values_.end(), initial_row_.begin(), initial_row_.end());
  ++rows_;
  return values_.data() + (rows_ - 1) * static_cast<std::size_t>(actions_);
}

float QTable::maxValue(StateIndex s) const {
  const float* r = row(s);
  return *std::max_element(r, r + actions_);
}

std::size_t QTable::bytes() const {
  if (!sparse_) return values_.size() * sizeof(float);
  return values_.capacity() * sizeof(float) + keys_.capacity() * sizeof(StateIndex) + slots_.capacity() * sizeof(std::int64_t);
}

std::uint64_t QTable::hash() const {
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&h](const void* data, std::size_t size) {
    const unsigned char* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < size; ++i) {
      h ^= p[i];
      h *= 1099511628211ull;
    }
  };
  const std::size_t rowBytes = static_cast<std::size_t>(actions_) * sizeof(float);
  auto add = [&](StateIndex s) {
    const float* r = row(s);
    if (std::memcmp(r, initial_row_.data(), rowBytes) == 0) return;  // as never written
    mix(&s, sizeof s);
    mix(r, rowBytes);
  };
  if (!sparse_) {
    for (StateIndex s = 0; s < states_; ++s) add(s);
    return h;
  }
  std::vector<StateIndex> states;
  states.reserve(rows_);
  for (const StateIndex k : keys_) {
    if (k >= 0) states.push_back(k);
  }
  std::sort(states.begin(), states.end());
  for (const StateIndex s : states) add(s);
  return h;
}

void updateQ(QTable& q, StateIndex s, int a, float reward, StateIndex next, bool terminal, float gamma, float alpha) {
  const float target = reward + (terminal ? 0.0f : gamma * q.maxValue(next));
  float& v = q.value(s, a);
  v = alpha >= 1.0f ? target : v + alpha * (target - v);
}

}  // namespace kine::learn
