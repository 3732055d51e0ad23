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
    strides_.push_back(static_cast<int>(size));
    size *= d.count;
    if (size > (std::int64_t{1} << 31) - 1) throw std::invalid_argument("state space: more than 2^31 states");
  }
  size_ = static_cast<int>(size);
}

int StateSpace::pack(std::span<const int> coords) const {
  int s = 0;
  for (std::size_t d = 0; d < dims_.size(); ++d) s += coords[d] * strides_[d];
  return s;
}

void StateSpace::unpack(int state, std::span<int> coords) const {
  for (std::size_t d = 0; d < dims_.size(); ++d) coords[d] = (state / strides_[d]) % dims_[d].count;
}

bool StateSpace::forbidden(int state) const {
  for (std::size_t d = 0; d < dims_.size(); ++d) {
    if (dims_[d].forbidden(coordinate(state, static_cast<int>(d)))) return true;
  }
  return false;
}

}  // namespace kine::learn
