#include "render/raster.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

namespace kine::render {

namespace {

// A "nice" step (1, 2 or 5 times a power of ten) near `raw`.
float niceStep(float raw) {
  const float p = std::pow(10.0f, std::floor(std::log10(raw)));
  for (const float m : {1.0f, 2.0f, 5.0f, 10.0f}) {
    if (raw <= m * p) return m * p;
  }
  return 10.0f * p;
}

}  // namespace

float srgb(float linear) {
  linear = std::clamp(linear, 0.0f, 1.0f);
  return linear <= 0.0031308f ? 12.92f * linear : 1.055f * std::pow(linear, 1.0f / 2.4f) - 0.055f;
}
glm::vec3 srgb(const glm::vec3& c) { return {srgb(c.x), srgb(c.y), srgb(c.z)}; }

void PanelRaster::resetBounds() {
  body_min = glm::vec2(std::numeric_limits<float>::max());
  body_max = glm::vec2(-std::numeric_limits<float>::max());
}

void PanelRaster::polygon(const PanelView& view, std::initializer_list<glm::vec3> world, const glm::vec3& fill, float opacity, bool seam,
                          bool body, std::vector<Shape>& out) {
  poly_.clear();
  for (const glm::vec3& p : world) poly_.push_back(view.camera.view(p));
  clipNear(poly_, view.near, scratch_);
  if (poly_.size() < 3) return;
  Shape s;
  s.kind = Shape::kPolygon;
  for (const glm::vec3& v : poly_) {
    const glm::vec2 q = view.toPixels(view.camera.project(v));
    s.points.emplace_back(q);
    if (body) {
      body_min = glm::min(body_min, q);
      body_max = glm::max(body_max, q);
    }
  }
  s.fill = fill;
  s.opacity = opacity;
  if (seam && opacity >= 1.0f) {
    s.stroke = fill;
    s.stroke_width = 0.6f;
  }
  out.push_back(std::move(s));
}

void PanelRaster::floor(const PanelView& view, const glm::vec3& centre, float radius, float floor_y, std::vector<Shape>& out) {
  const float tile = niceStep(radius / 2.5f);
  const float reach = 2.2f * radius;
  const int x0 = static_cast<int>(std::floor((centre.x - reach) / tile)), x1 = static_cast<int>(std::ceil((centre.x + reach) / tile));
  const int z0 = static_cast<int>(std::floor((centre.z - reach) / tile)), z1 = static_cast<int>(std::ceil((centre.z + reach) / tile));
  for (int i = x0; i < x1; ++i) {
    for (int j = z0; j < z1; ++j) {
      const float ax = static_cast<float>(i) * tile, az = static_cast<float>(j) * tile, y = floor_y;
      const glm::vec3 c = ((i + j) & 1) ? glm::vec3(0.80f, 0.80f, 0.78f) : glm::vec3(0.70f, 0.71f, 0.70f);
      polygon(view, {{ax, y, az}, {ax + tile, y, az}, {ax + tile, y, az + tile}, {ax, y, az + tile}}, srgb(c), 1.0f, true, false, out);
    }
  }
}

void PanelRaster::shadow(const PanelView& view, const std::vector<Triangle>& triangles, const glm::vec3& toLight, float floor_y,
                         std::vector<Shape>& out) {
  const glm::vec3 shadowDir = -toLight;
  Shape group;
  group.kind = Shape::kGroupBegin;
  group.opacity = 0.28f;
  out.push_back(group);
  for (const Triangle& t : triangles) {
    if (t.role != Role::kBody) continue;
    glm::vec3 q[3];
    for (int c = 0; c < 3; ++c) {
      const float h = t.p[c].y - floor_y;
      q[c] = t.p[c] + shadowDir * (h / -shadowDir.y);
      q[c].y = floor_y;
    }
    polygon(view, {q[0], q[1], q[2]}, glm::vec3(0.18f, 0.18f, 0.2f), 1.0f, true, false, out);
  }
  Shape end;
  end.kind = Shape::kGroupEnd;
  out.push_back(end);
}

// Halves a triangle across its longest edge until every edge is at most `longest` or it has
// been halved `max_level` times, into pieces_.
void PanelRaster::split(const Triangle& t, float longest, int max_level) {
  stack_.clear();
  stack_.emplace_back(t, 0);
  while (!stack_.empty()) {
    auto [c, level] = stack_.back();
    stack_.pop_back();
    int e = 0;
    float best = -1;
    for (int i = 0; i < 3; ++i) {
      const float len = glm::distance(c.p[i], c.p[(i + 1) % 3]);
      if (len > best) best = len, e = i;
    }
    if (best <= longest || level >= max_level) {
      pieces_.push_back(c);
      continue;
    }
    const glm::vec3 a = c.p[e], b = c.p[(e + 1) % 3], o = c.p[(e + 2) % 3], m = 0.5f * (a + b);
    Triangle x = c, y = c;
    x.p[0] = a, x.p[1] = m, x.p[2] = o;
    y.p[0] = m, y.p[1] = b, y.p[2] = o;
    stack_.emplace_back(x, level + 1);
    stack_.emplace_back(y, level + 1);
  }
}

// A piece hides the body where a body point (a triangle's corner or centre, at most 1024 of
// them) lies inside it on the picture and farther from the camera than it.
void PanelRaster::collectBodyPoints(const PanelView& view, const std::vector<Triangle>& triangles) {
  body_points_.clear();
  body_lo_ = glm::vec2(std::numeric_limits<float>::max());
  body_hi_ = glm::vec2(-std::numeric_limits<float>::max());
  for (const Triangle& t : triangles) {
    if (t.role != Role::kBody) continue;
    const glm::vec3 centroid = (t.p[0] + t.p[1] + t.p[2]) / 3.0f;
    for (const glm::vec3& p : {t.p[0], t.p[1], t.p[2], centroid}) {
      const glm::vec3 v = view.camera.view(p);
      if (v.z > -view.near) continue;
      body_points_.push_back({v.z, view.camera.project(v)});
      body_lo_ = glm::min(body_lo_, body_points_.back().second);
      body_hi_ = glm::max(body_hi_, body_points_.back().second);
    }
  }
  stride_ = std::max<std::size_t>(1, body_points_.size() / 1024);
}

bool PanelRaster::hidesBody(const PanelView& view, const Triangle& t) const {
  if (t.role == Role::kBody || body_points_.empty()) return false;
  const Camera& cam = view.camera;
  glm::vec2 q[3];
  float nearest = -std::numeric_limits<float>::max();
  for (int c = 0; c < 3; ++c) {
    const glm::vec3 v = cam.view(t.p[c]);
    if (v.z > -view.near) return false;
    q[c] = cam.project(v);
    nearest = std::max(nearest, v.z);
  }
  const glm::vec2 lo2 = glm::min(q[0], glm::min(q[1], q[2])), hi2 = glm::max(q[0], glm::max(q[1], q[2]));
  if (lo2.x > body_hi_.x || hi2.x < body_lo_.x || lo2.y > body_hi_.y || hi2.y < body_lo_.y) return false;  // beside the body
  const float area = (q[1].x - q[0].x) * (q[2].y - q[0].y) - (q[2].x - q[0].x) * (q[1].y - q[0].y);
  if (!(std::fabs(area) > 0)) return false;
  for (std::size_t i = 0; i < body_points_.size(); i += stride_) {
    const auto& [z, p] = body_points_[i];
    if (!(z < nearest)) continue;  // the body point is nearer than the whole piece
    auto edge = [&](const glm::vec2& a, const glm::vec2& b) { return (b.x - a.x) * (p.y - a.y) - (p.x - a.x) * (b.y - a.y); };
    const float e0 = edge(q[0], q[1]), e1 = edge(q[1], q[2]), e2 = edge(q[2], q[0]);
    if ((e0 >= 0 && e1 >= 0 && e2 >= 0) || (e0 <= 0 && e1 <= 0 && e2 <= 0)) {
      // Inside; and behind the piece's plane there, not just behind its nearest corner.
      const float w0 = e1 / area, w1 = e2 / area, w2 = e0 / area;
      const float depthHere = w0 * cam.view(t.p[0]).z + w1 * cam.view(t.p[1]).z + w2 * cam.view(t.p[2]).z;
      if (z < depthHere) return true;
    }
  }
  return false;
}

void PanelRaster::triangles(const PanelView& view, const std::vector<Triangle>& triangles, const glm::vec3& toLight, float longest,
                            int object_count, std::vector<Shape>& out) {
  const Camera& cam = view.camera;
  // Large triangles are split first: painter's order by centroid depth is only right for
  // pieces small against the distances between objects.
  pieces_.clear();
  int maxLevel = 9;
  while (maxLevel > 0 && (triangles.size() << maxLevel) > (std::size_t{1} << 18)) --maxLevel;
  for (const Triangle& t : triangles) split(t, longest, maxLevel);
  order_.clear();
  for (std::size_t i = 0; i < pieces_.size(); ++i) {
    const Triangle& t = pieces_[i];
    const float z = (cam.view(t.p[0]).z + cam.view(t.p[1]).z + cam.view(t.p[2]).z) / 3.0f;
    order_.push_back({z, static_cast<int>(i)});
  }
  std::stable_sort(order_.begin(), order_.end(), [](const Drawn& a, const Drawn& b) { return a.depth < b.depth; });
  collectBodyPoints(view, triangles);
  // An object (or, without one, a piece) that hides some of the body turns see-through whole.
  see_through_.assign(static_cast<std::size_t>(object_count), 0);
  for (const Drawn& d : order_) {
    const Triangle& t = pieces_[d.triangle];
    if (t.object >= 0 && !see_through_[t.object] && hidesBody(view, t)) see_through_[t.object] = 1;
  }
  for (const Drawn& d : order_) {
    const Triangle& t = pieces_[d.triangle];
    glm::vec3 normal = glm::cross(t.p[1] - t.p[0], t.p[2] - t.p[0]);
    const float area = glm::length(normal);
    if (!(area > 0)) continue;
    normal /= area;
    const glm::vec3 toEye = glm::normalize(cam.eye - (t.p[0] + t.p[1] + t.p[2]) / 3.0f);
    if (glm::dot(normal, toEye) < 0) normal = -normal;  // two-sided
    const float light = 0.32f + 0.68f * std::max(0.0f, glm::dot(normal, toLight));
    const bool seeThrough = t.role != Role::kBody && (t.object >= 0 ? see_through_[t.object] != 0 : hidesBody(view, t));
    polygon(view, {t.p[0], t.p[1], t.p[2]}, srgb(t.colour * light), seeThrough ? kSeeThrough : 1.0f, true, t.role == Role::kBody, out);
  }
}

}  // namespace kine::render
