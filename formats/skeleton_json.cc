#include "formats/skeleton_json.h"

#include <cmath>

namespace kine::formats {

namespace {
// Rounded so that the text is stable and readable: metres to a micrometre, degrees to 1e-4
// (limits are kept as float radians, which do not give whole degrees back exactly).
double roundTo(double v, double scale) {
  const double r = std::round(v * scale) / scale;
  return r == 0.0 ? 0.0 : r;  // no "-0.0"
}
double round6(double v) { return roundTo(v, 1e6); }
double degrees(float radians) { return roundTo(radians * 180.0 / 3.14159265358979323846, 1e4); }
nlohmann::ordered_json vec(const glm::vec3& v) { return {round6(v.x), round6(v.y), round6(v.z)}; }
}  // namespace

nlohmann::ordered_json skeletonToJson(const Skeleton& s, float height) {
  nlohmann::ordered_json joints = nlohmann::ordered_json::array();
  for (int j = 0; j < s.jointCount(); ++j) {
    nlohmann::ordered_json joint;
    joint["name"] = s.name(j);
    joint["parent"] = s.parent(j);
    joint["offset"] = vec(s.restOffset(j));
    nlohmann::ordered_json dofs = nlohmann::ordered_json::array();
    for (const Dof& d : s.dofs(j)) {
      dofs.push_back({{"name", d.name},
                      {"axis", vec(d.axis)},
                      {"min_degrees", degrees(d.min_radians)},
                      {"max_degrees", degrees(d.max_radians)}});
    }
    joint["dofs"] = dofs;
    if (s.box(j)) {
      const Obb& b = *s.box(j);
      joint["box"] = {{"center", vec(b.center)},
                      {"axes", {vec(b.axes[0]), vec(b.axes[1]), vec(b.axes[2])}},
                      {"half_extents", vec(b.half_extents)}};
    } else {
      joint["box"] = nullptr;
    }
    joints.push_back(joint);
  }
  nlohmann::ordered_json out;
  out["height"] = round6(height);
  out["joints"] = joints;
  return out;
}

}  // namespace kine::formats
