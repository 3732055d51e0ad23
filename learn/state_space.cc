#include "learn/state_space.h"

#include <stdexcept>

namespace kine::learn {

StateSpace::StateSpace(std::vector<Dimension> dims) : dims_(std::move(dims)) {
  std::int64_t size = 1;
  for (const Dimension& d : dims_) {
    const int least = d.forbidden_ends ? 3 : 1;
    if (d.count < least) {
      throw std::invalid_argument("state dimension '" + d.name + "': expected at least " + std::to_string(least) +
                                  " values, got " + std::to_string(d.count));
    }
    strides_.push_back(size);
    // Below 2^62, so that a memo's (state, event) index, up to twice the size, fits.
    if (size >= ((std::int64_t{1} << 62) + d.count - 1) / d.count) {
      throw std::invalid_argument("state space: expected fewer than 2^62 states, got 2^62 or more at dimension '" + d.name + "'");
    }
    size *= d.count;
  }
  size_ = size;
  small_ = size_ < (std::int64_t{1} << 31);
}

StateIndex StateSpace::pack(std::span<const int> coords) const {
  StateIndex s = 0;
  for (std::size_t d = 0; d < dims_.size(); ++d) s += coords[d] * strides_[d];
  return s;
}

void StateSpace::unpack(StateIndex state, std::span<int> coords) const {
  for (std::size_t d = 0; d < dims_.size(); ++d) coords[d] = coordinate(state, static_cast<int>(d));
}

bool StateSpace::forbidden(StateIndex state) const {
  for (std::size_t d = 0; d < dims_.size(); ++d) {
    if (dims_[d].forbidden(coordinate(state, static_cast<int>(d)))) return true;
  }
  return false;
}

}  // namespace kine::learn
