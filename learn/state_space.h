// Discrete state spaces: a few dimensions (joint angles, palm coordinates, walk position,
// door bit) packed into one index with mixed radix. A joint dimension carries one forbidden
// value past each end of its range (the paper's "forbidden states"): entering one is an
// illegal move.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace kine::learn {

enum class DimensionKind { kJoint, kPalm, kWalk, kEvent };  // kEvent: the task's event bit (door open, cup held)

struct Dimension {
  std::string name;        // "arm up/down", "walk", ...
  DimensionKind kind = DimensionKind::kJoint;
  int count = 1;           // values, forbidden ends included
  bool forbidden_ends = false;  // values 0 and count-1 are forbidden
  double first = 0.0;      // value of index 0 (degrees for joints, metres otherwise)
  double step = 0.0;       // value(i) = first + i * step

  double value(int i) const { return first + step * i; }
  bool forbidden(int i) const { return forbidden_ends && (i == 0 || i == count - 1); }
};

class StateSpace {
 public:
  StateSpace() = default;
  // Throws std::invalid_argument if a dimension has fewer than one value (three with
  // forbidden ends) or the product overflows 2^31.
  explicit StateSpace(std::vector<Dimension> dims);

  int size() const { return size_; }
  int dimensionCount() const { return static_cast<int>(dims_.size()); }
  const Dimension& dimension(int d) const { return dims_[d]; }
  std::span<const Dimension> dimensions() const { return dims_; }

  // Coordinates (one per dimension) <-> index; coordinate d varies fastest for d = 0.
  int pack(std::span<const int> coords) const;
  void unpack(int state, std::span<int> coords) const;
  int coordinate(int state, int d) const { return (state / strides_[d]) % dims_[d].count; }
  // The state with coordinate d moved by delta (no range check).
  int moved(int state, int d, int delta) const { return state + delta * strides_[d]; }
  bool forbidden(int state) const;

 private:
  std::vector<Dimension> dims_;
  std::vector<int> strides_;
  int size_ = 0;
};

}  // namespace kine::learn
