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

// A state's index in its space: 64 bits, so that spaces past 2^31 states (two arms under fk6
// control, about 4 x 10^11) index like the small ones.
using StateIndex = std::int64_t;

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
  // forbidden ends) or the product reaches 2^62.
  explicit StateSpace(std::vector<Dimension> dims);

  StateIndex size() const { return size_; }
  int dimensionCount() const { return static_cast<int>(dims_.size()); }
  const Dimension& dimension(int d) const { return dims_[d]; }
  std::span<const Dimension> dimensions() const { return dims_; }

  // Coordinates (one per dimension) <-> index; coordinate d varies fastest for d = 0.
  StateIndex pack(std::span<const int> coords) const;
  void unpack(StateIndex state, std::span<int> coords) const;
  int coordinate(StateIndex state, int d) const {
    // 32-bit division where the space allows it: it is the environment step's hot path.
    if (small_) return static_cast<int>(static_cast<std::uint32_t>(state) / static_cast<std::uint32_t>(strides_[d]) %
                                        static_cast<std::uint32_t>(dims_[d].count));
    return static_cast<int>((state / strides_[d]) % dims_[d].count);
  }
  // The state with coordinate d moved by delta (no range check).
  StateIndex moved(StateIndex state, int d, int delta) const { return state + delta * strides_[d]; }
  bool forbidden(StateIndex state) const;

 private:
  std::vector<Dimension> dims_;
  std::vector<StateIndex> strides_;
  StateIndex size_ = 0;
  bool small_ = true;  // size_ < 2^31
};

}  // namespace kine::learn
