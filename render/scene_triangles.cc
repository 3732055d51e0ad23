#include "render/scene_triangles.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

namespace kine::render {

namespace {

const glm::vec3 kBodyColour(0.35f, 0.50f, 0.78f);
const glm::vec3 kHandColour(0.95f, 0.55f, 0.25f);
const glm::vec3 kWallColour(0.86f, 0.82f, 0.74f);
const glm::vec3 kDoorColour(0.55f, 0.33f, 0.18f);
const glm::vec3 kKnobColour(0.95f, 0.75f, 0.15f);
const glm::vec3 kObstacleColour(0.45f, 0.62f, 0.42f);

Obb worldOf(const Transform& t, const Obb& local) {
  Obb w;
  w.center = t.apply(local.center);
  const glm::mat3 r = glm::mat3_cast(t.rotation);
  w.axes = r * local.axes;
  w.half_extents = local.half_extents;
  return w;
}

}  // namespace

void appendBoxTriangles(const glm::vec3& centre, const glm::vec3 axes[3], const glm::vec3& half, const glm::vec3& colour, Role role,
                        std::vector<Triangle>& out, int object) {
  auto corner = [&](int sx, int sy, int sz) {
    return centre + axes[0] * (half.x * static_cast<float>(sx)) + axes[1] * (half.y * static_cast<float>(sy)) +
           axes[2] * (half.z * static_cast<float>(sz));
  };
  // Each face: its outward axis and sign; corners counter-clockwise seen from outside.
  for (int axis = 0; axis < 3; ++axis) {
    for (int sign : {-1, 1}) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      glm::vec3 q[4];
      const int su[4] = {-1, 1, 1, -1}, sv[4] = {-1, -1, 1, 1};
      for (int k = 0; k < 4; ++k) {
        int s[3];
        s[axis] = sign;
        s[u] = su[k] * sign;  // flipping u on the negative face keeps the winding outward
        s[v] = sv[k];
        q[k] = corner(s[0], s[1], s[2]);
      }
      out.push_back({{q[0], q[1], q[2]}, colour, role, object});
      out.push_back({{q[0], q[2], q[3]}, colour, role, object});
    }
  }
}

void appendObbTriangles(const Obb& box, const glm::vec3& colour, Role role, std::vector<Triangle>& out, int object) {
  const glm::vec3 axes[3] = {box.axes[0], box.axes[1], box.axes[2]};
  appendBoxTriangles(box.center, axes, box.half_extents, colour, role, out, object);
}

void appendBodyTriangles(const Skeleton& s, const Pose& pose, int hand, std::vector<Triangle>& out) {
  for (int j = 0; j < s.jointCount(); ++j) {
    if (!s.box(j)) continue;
    bool inHand = false;
    for (int p = j; p >= 0 && !inHand; p = s.parent(p)) inHand = p == hand;
    appendObbTriangles(worldOf(pose.world[j], *s.box(j)), inHand ? kHandColour : kBodyColour, Role::kBody, out);
  }
}

void appendBoneTriangles(const Skeleton& s, const Pose& pose, float rigSize, const std::vector<bool>& bone, std::vector<Triangle>& out) {
  for (int j = 0; j < s.jointCount(); ++j) {
    const int p = s.parent(j);
    if (p < 0 || !bone[j]) continue;
    const glm::vec3 a = pose.world[p].translation, b = pose.world[j].translation;
    const float len = glm::distance(a, b);
    if (len < 1e-4f * rigSize) continue;
    const glm::vec3 along = (b - a) / len;
    glm::vec3 side = std::fabs(along.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
    side = glm::normalize(glm::cross(along, side));
    const glm::vec3 third = glm::cross(along, side);
    const float thick = std::clamp(0.1f * len, 0.0075f * rigSize, 0.03f * rigSize);
    const glm::vec3 axes[3] = {along, side, third};
    appendBoxTriangles(0.5f * (a + b), axes, {0.5f * len, thick, thick}, kBodyColour, Role::kBody, out);
  }
}

std::vector<bool> framedObjects(const Scene& scene, const MotionClip& clip, bool doorTask, float reach) {
  glm::vec3 wayLo(std::numeric_limits<float>::max()), wayHi(-std::numeric_limits<float>::max());
  for (int f = 0; f < clip.frameCount(); ++f) {
    wayLo = glm::min(wayLo, clip.translation(f, 0));
    wayHi = glm::max(wayHi, clip.translation(f, 0));
  }
  auto nearTheWay = [&](const Obb& box) {
    for (int k = 0; k < 3; k += 2) {
      float extent = 0;
      for (int i = 0; i < 3; ++i) extent += std::fabs(box.axes[i][k]) * box.half_extents[i];
      if (box.center[k] - extent > wayHi[k] + reach || box.center[k] + extent < wayLo[k] - reach) return false;
    }
    return true;
  };
  const int knob = scene.findObject("knob"), door = scene.findObject("door");
  std::vector<bool> framed(scene.objects.size());
  for (int i = 0; i < static_cast<int>(scene.objects.size()); ++i) {
    const bool obstacle = i > std::max(knob, door);
    framed[i] = (doorTask && (i == knob || i == door)) || (obstacle && nearTheWay(scene.objects[i].box));
  }
  return framed;
}

void appendSceneTriangles(const Scene& scene, std::span<const float> angles, std::span<const glm::vec3> offsets, const std::vector<bool>& framed,
                          std::vector<Triangle>& out) {
  const int knob = scene.findObject("knob"), door = scene.findObject("door");
  for (int i = 0; i < static_cast<int>(scene.objects.size()); ++i) {
    const bool obstacle = i > std::max(knob, door);
    const bool carried = scene.objects[i].mover >= 0;
    appendObbTriangles(worldBox(scene, i, angles, offsets),
                       carried ? kKnobColour : i == knob ? kKnobColour : i == door ? kDoorColour : obstacle ? kObstacleColour : kWallColour,
                       framed[i] ? Role::kTarget : Role::kScenery, out, i);
  }
}

Mark goalOutline(const Obb& g) {
  Mark region;
  const float sx[5] = {-1, 1, 1, -1, -1}, sz[5] = {-1, -1, 1, 1, -1};
  for (int k = 0; k < 5; ++k) {
    glm::vec3 p = g.center + g.axes[0] * (sx[k] * g.half_extents.x) + g.axes[2] * (sz[k] * g.half_extents.z);
    p.y = 0.005f;
    region.line.push_back(p);
  }
  region.label = "goal";
  region.colour = {0.15f, 0.6f, 0.25f};
  return region;
}

Mark doorSwing(const Scene& scene, int door, float angle, const std::string& label) {
  const SceneHinge& hg = scene.hinges[scene.objects[door].hinge];
  const Obb closed = scene.objects[door].box;
  glm::vec3 edge = closed.center - hg.pivot;
  edge.y = 0;
  edge = edge * 2.0f;  // the hinge is on one edge: the free edge is twice the centre's distance
  Mark arc;
  for (int k = 0; k <= 24; ++k) {
    const float t = angle * static_cast<float>(k) / 24.0f;
    glm::vec3 p = hg.pivot + glm::angleAxis(t, hg.axis) * edge;
    p.y = 0.005f;
    arc.line.push_back(p);
  }
  arc.label = label;
  arc.colour = {0.1f, 0.45f, 0.8f};
  return arc;
}

void appendMeshTriangles(const formats::GltfScenePose& meshes, const std::vector<formats::PosedTriangle>& posed, float unit,
                         std::vector<Triangle>& out, float& floor) {
  for (const formats::PosedTriangle& t : posed) {
    const std::string& name = meshes.nodeName(t.node);
    const Role role = name == "wall left" || name == "wall right" || name == "lintel" ? Role::kScenery
                      : name == "door" || name == "knob"                              ? Role::kTarget
                                                                                       : Role::kBody;
    out.push_back({{unit * t.p[0], unit * t.p[1], unit * t.p[2]}, t.colour, role, t.node});
    for (const glm::vec3& p : t.p) floor = std::min(floor, unit * p.y);
  }
}

}  // namespace kine::render
