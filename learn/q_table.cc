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
std::size_t slotOf(int s, std::size_t mask) {
  std::uint64_t h = static_cast<std::uint32_t>(s) * 0x9E3779B97F4A7C15ull;
  return static_cast<std::size_t>(h >> 32) & mask;
}
}  // namespace

QTable::QTable(int states, int actions, float initial, TableKind kind) : states_(states), actions_(actions) {
  if (states <= 0 || actions <= 0) {
    throw std::invalid_argument("Q table: expected positive state and action counts, got " + std::to_string(states) +
                                " x " + std::to_string(actions));
  }
  const std::size_t denseBytes = static_cast<std::size_t>(states) * actions * sizeof(float);
  sparse_ = kind == TableKind::kSparse || (kind == TableKind::kAuto && denseBytes > kSparseAboveBytes);
  if (!sparse_) {
    values_.assign(static_cast<std::size_t>(states) * actions, initial);
    return;
  }
  initial_row_.assign(actions, initial);
  keys_.assign(1024, -1);
  slots_.assign(1024, -1);
  values_.reserve(static_cast<std::size_t>(512) * actions);
}

int QTable::find(int s) const {
  const std::size_t mask = keys_.size() - 1;
  for (std::size_t i = slotOf(s, mask);; i = (i + 1) & mask) {
    if (keys_[i] == s) return slots_[i];
    if (keys_[i] < 0) return -1;
  }
}

void QTable::grow() {
  const std::size_t capacity = keys_.size() * 2, mask = capacity - 1;
  std::vector<int> keys(capacity, -1), slots(capacity, -1);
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

float* QTable::writableRow(int s) {
  if (!sparse_) return values_.data() + static_cast<std::size_t>(s) * actions_;
  const int r = find(s);
  if (r >= 0) return values_.data() + static_cast<std::size_t>(r) * actions_;
  if (2 * (rows_ + 1) > keys_.size()) grow();  // at most half full: probes stay short
  const std::size_t mask = keys_.size() - 1;
  std::size_t i = slotOf(s, mask);
  while (keys_[i] >= 0) i = (i + 1) & mask;
  keys_[i] = s;
  slots_[i] = static_cast<int>(rows_);
  values_.insert(values_.end(), initial_row_.begin(), initial_row_.end());
  ++rows_;
  return values_.data() + (rows_ - 1) * static_cast<std::size_t>(actions_);
}

float QTable::maxValue(int s) const {
  const float* r = row(s);
  return *std::max_element(r, r + actions_);
}

std::size_t QTable::bytes() const {
  if (!sparse_) return values_.size() * sizeof(float);
  return values_.capacity() * sizeof(float) + (keys_.capacity() + slots_.capacity()) * sizeof(int);
}

std::uint64_t QTable::hash() const {
  std::uint64_t h = 1469598103934665603ull;
  for (int s = 0; s < states_; ++s) {
    const unsigned char* p = reinterpret_cast<const unsigned char*>(row(s));
    for (std::size_t i = 0; i < static_cast<std::size_t>(actions_) * sizeof(float); ++i) {
      h ^= p[i];
      h *= 1099511628211ull;
    }
  }
  return h;
}

void updateQ(QTable& q, int s, int a, float reward, int next, bool terminal, float gamma, float alpha) {
  const float target = reward + (terminal ? 0.0f : gamma * q.maxValue(next));
  float& v = q.value(s, a);
  v = alpha >= 1.0f ? target : v + alpha * (target - v);
}

}  // namespace kine::learn
