// Seeded random box pairs shared by the OBB benchmarks: centres in a 2 m cube, half extents
// 5 cm to 50 cm, uniform random rotations; about half of the pairs overlap.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include <glm/gtc/quaternion.hpp>

#include "kine/obb.h"

namespace kine::bench {

inline Obb randomBox(std::mt19937_64& rng) {
  std::uniform_real_distribution<float> pos(-0.6f, 0.6f), ext(0.05f, 0.5f);
  std::normal_distribution<float> n(0.0f, 1.0f);
  glm::quat q(n(rng), n(rng), n(rng), n(rng));
  q = glm::normalize(q);
  Obb b;
  b.center = {pos(rng), pos(rng), pos(rng)};
  b.axes = glm::mat3_cast(q);
  b.half_extents = {ext(rng), ext(rng), ext(rng)};
  return b;
}

struct BoxPair {
  Obb a, b;
};

inline std::vector<BoxPair> randomPairs(std::size_t count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<BoxPair> pairs(count);
  for (BoxPair& p : pairs) {
    p.a = randomBox(rng);
    p.b = randomBox(rng);
  }
  return pairs;
}

}  // namespace kine::bench
