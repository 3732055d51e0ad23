// Builds a Biped, tests two boxes and prints the skeleton's joint count: proof that the
// installed headers, libraries and CMake package work together.
#include <iostream>

#include "formats/skeleton_json.h"
#include "kine/biped.h"
#include "kine/obb.h"

int main() {
  const kine::Skeleton s = kine::makeBiped();
  kine::Obb a, b;
  a.half_extents = b.half_extents = glm::vec3(1.0f);
  b.center = glm::vec3(2.0f, 0.0f, 0.0f);
  const auto json = kine::formats::skeletonToJson(s, 1.75f);
  std::cout << s.jointCount() << " " << kine::overlaps(a, b) << " " << json["joints"].size() << "\n";
  return s.jointCount() == 29 && kine::overlaps(a, b) && json["joints"].size() == 29 ? 0 : 1;
}
