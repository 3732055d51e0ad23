#include "formats/render.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <stdexcept>

#include <cairo.h>
#include <glm/geometric.hpp>
#include <glm/mat4x4.hpp>

#include "formats/detail/xml_text.h"
#include "formats/text.h"

namespace kine::formats {

namespace {

constexpr float kFovY = 0.61f;        // 35 degrees: a portrait lens, little distortion
constexpr float kNear = 0.02f;        // in units of the fitted radius
constexpr float kCaptionShare = 0.09f;
constexpr float kSeeThrough = 0.22f;  // opacity of scenery between the camera and the body

float srgb(float linear) {
  linear = std::clamp(linear, 0.0f, 1.0f);
  return linear <= 0.0031308f ? 12.92f * linear : 1.055f * std::pow(linear, 1.0f / 2.4f) - 0.055f;
}
glm::vec3 srgb(const glm::vec3& c) { return {srgb(c.x), srgb(c.y), srgb(c.z)}; }

bool finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

struct Camera {
  glm::vec3 eye{0.0f}, right{1, 0, 0}, up{0, 1, 0}, back{0, 0, 1};  // view basis (looking along -back)
  float focal = 1.0f;
  // View space: x right, y up, z toward the viewer (visible points have z < 0).
  glm::vec3 view(const glm::vec3& p) const {
    const glm::vec3 d = p - eye;
    return {glm::dot(d, right), glm::dot(d, up), glm::dot(d, back)};
  }
  glm::vec2 project(const glm::vec3& v) const { return {focal * v.x / -v.z, -focal * v.y / -v.z}; }
};

// The camera of a view: aimed at the centre of the bounds, far enough for the bounding
// sphere to fit the lens.
Camera placeCamera(const RenderOptions& o, const glm::vec3& centre, float radius) {
  const glm::vec3 worldUp(0, 1, 0);
  glm::vec3 heading = o.heading;
  heading.y = 0;
  heading = glm::normalize(heading);
  const glm::vec3 rightOfCharacter = glm::cross(heading, worldUp);
  glm::vec3 toEye;
  switch (o.view) {
    case RenderView::kFront: toEye = heading + 0.18f * worldUp; break;
    case RenderView::kSide: toEye = rightOfCharacter + 0.18f * worldUp; break;
    // 35 degrees off the back, 30 above: the goal ahead faces the camera more than it turns away.
    default: toEye = (-heading * 0.819f + rightOfCharacter * 0.574f) * 0.87f + 0.5f * worldUp; break;
  }
  toEye = glm::normalize(toEye);
  Camera c;
  const float distance = radius / std::sin(0.5f * kFovY) * 1.05f;
  c.eye = centre + toEye * distance;
  c.back = toEye;
  c.right = glm::normalize(glm::cross(worldUp, c.back));
  c.up = glm::cross(c.back, c.right);
  c.focal = 1.0f / std::tan(0.5f * kFovY);
  return c;
}

// Sutherland-Hodgman against the near plane z = -near, in view space.
void clipNear(std::vector<glm::vec3>& poly, float near, std::vector<glm::vec3>& scratch) {
  scratch.clear();
  const std::size_t n = poly.size();
  for (std::size_t i = 0; i < n; ++i) {
    const glm::vec3& a = poly[i];
    const glm::vec3& b = poly[(i + 1) % n];
    const bool ina = a.z <= -near, inb = b.z <= -near;
    if (ina) scratch.push_back(a);
    if (ina != inb) {
      const float t = (-near - a.z) / (b.z - a.z);
      scratch.push_back(a + (b - a) * t);
    }
  }
  poly.swap(scratch);
}

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

// A "nice" step (1, 2 or 5 times a power of ten) near `raw`.
float niceStep(float raw) {
  const float p = std::pow(10.0f, std::floor(std::log10(raw)));
  for (const float m : {1.0f, 2.0f, 5.0f, 10.0f}) {
    if (raw <= m * p) return m * p;
  }
  return 10.0f * p;
}

std::string hex(const glm::vec3& c) {
  char buf[8];
  auto b = [](float v) { return static_cast<int>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f)); };
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", b(c.x), b(c.y), b(c.z));
  return buf;
}

using detail::escapeXml;

}  // namespace

RenderView parseRenderView(const std::string& name) {
  if (name == "front") return RenderView::kFront;
  if (name == "side") return RenderView::kSide;
  if (name == "three-quarter") return RenderView::kThreeQuarter;
  throw std::invalid_argument("--view: expected front, side or three-quarter, got '" + name + "'");
}

void validate(const RenderOptions& o) {
  if (o.width < 64 || o.width > 16384) throw std::invalid_argument("render width: expected 64 to 16384 pixels, got " + std::to_string(o.width));
  if (o.height < 64 || o.height > 16384) throw std::invalid_argument("render height: expected 64 to 16384 pixels, got " + std::to_string(o.height));
  if (!finite(o.heading) || std::hypot(o.heading.x, o.heading.z) < 1e-6f) {
    throw std::invalid_argument("render heading: expected a direction along the floor, got one without");
  }
  if (!std::isfinite(o.floor_y) || !std::isfinite(o.size_hint) || o.size_hint < 0) {
    throw std::invalid_argument("render floor and size: expected finite values, the size at least 0");
  }
}

void appendBoxTriangles(const glm::vec3& centre, const glm::vec3 axes[3], const glm::vec3& half, const glm::vec3& colour,
                        RenderRole role, std::vector<RenderTriangle>& out, int object) {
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

std::vector<int> chooseFrames(int frameCount, int count, const std::vector<int>& keep) {
  std::vector<int> out;
  if (frameCount <= 0 || count <= 0) return out;
  count = std::min(count, frameCount);
  for (int k = 0; k < count; ++k) {
    out.push_back(count == 1 ? 0 : static_cast<int>(std::lround(static_cast<double>(k) * (frameCount - 1) / (count - 1))));
  }
  // Each key frame replaces the nearest chosen frame that is neither the first, the last nor
  // another key frame; with none left to replace it is not shown.
  std::vector<bool> fixed(out.size(), false);
  fixed.front() = fixed.back() = true;
  for (int f : keep) {
    if (f < 0 || f >= frameCount) continue;
    const auto at = std::find(out.begin(), out.end(), f);
    if (at != out.end()) {
      fixed[static_cast<std::size_t>(at - out.begin())] = true;
      continue;
    }
    int nearest = -1;
    for (std::size_t i = 0; i < out.size(); ++i) {
      if (!fixed[i] && (nearest < 0 || std::abs(out[i] - f) < std::abs(out[nearest] - f))) nearest = static_cast<int>(i);
    }
    if (nearest < 0) continue;
    out[nearest] = f;
    fixed[nearest] = true;
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

Picture renderFilmstrip(const std::vector<RenderFrame>& frames, const RenderOptions& o) {
  validate(o);
  if (frames.empty()) throw std::invalid_argument("render: expected at least one frame, got none");

  // Bounds of what the camera must show: the body and its targets (scenery only when there is
  // nothing else), per frame and over every frame.
  const int n = static_cast<int>(frames.size());
  bool onlyScenery = true;
  std::size_t total = 0;
  for (const RenderFrame& f : frames) total += f.triangles.size();
  if (total > kMaxRenderTriangles) {
    throw std::invalid_argument("render: expected at most " + std::to_string(kMaxRenderTriangles) + " triangles over the frames drawn, found " +
                                std::to_string(total) + " (draw fewer frames)");
  }
  for (const RenderFrame& f : frames) {
    for (const RenderTriangle& t : f.triangles) {
      for (const glm::vec3& p : t.p) {
        if (!finite(p)) throw std::invalid_argument("render: expected finite points, found one in frame " + std::to_string(f.frame));
      }
      onlyScenery = onlyScenery && t.role == RenderRole::kScenery;
    }
  }
  auto fitted = [&](const RenderTriangle& t) { return onlyScenery || t.role != RenderRole::kScenery; };
  const glm::vec3 none(std::numeric_limits<float>::max());
  glm::vec3 lo = none, hi = -none;
  std::vector<glm::vec3> frameLo(n, none), frameHi(n, -none);
  for (int k = 0; k < n; ++k) {
    for (const RenderTriangle& t : frames[k].triangles) {
      if (!fitted(t)) continue;
      for (const glm::vec3& p : t.p) frameLo[k] = glm::min(frameLo[k], p), frameHi[k] = glm::max(frameHi[k], p);
    }
    for (const RenderMark& m : frames[k].marks) {
      if (m.line.empty()) frameLo[k] = glm::min(frameLo[k], m.point), frameHi[k] = glm::max(frameHi[k], m.point);
      for (const glm::vec3& p : m.line) frameLo[k] = glm::min(frameLo[k], p), frameHi[k] = glm::max(frameHi[k], p);
    }
    if (frameLo[k].x > frameHi[k].x) frameLo[k] = frameHi[k] = glm::vec3(0.0f, o.floor_y, 0.0f);
    frameLo[k].y = std::min(frameLo[k].y, o.floor_y);
    lo = glm::min(lo, frameLo[k]);
    hi = glm::max(hi, frameHi[k]);
  }
  // A motion that travels further than the body is tall is followed: each frame's camera is
  // the same view moved with the body, so the body stays large; otherwise one camera shows
  // every frame, and they compare.
  float tall = o.size_hint, travel = 0, frameRadius = 0;
  for (int k = 0; k < n; ++k) {
    tall = std::max(tall, frameHi[k].y - o.floor_y);
    frameRadius = std::max(frameRadius, 0.5f * glm::length(frameHi[k] - frameLo[k]));
    for (int l = 0; l < k; ++l) {
      const glm::vec3 d = 0.5f * (frameLo[k] + frameHi[k] - frameLo[l] - frameHi[l]);
      travel = std::max(travel, std::hypot(d.x, d.z));
    }
  }
  const bool follow = travel > 0.75f * tall;
  const float radius = std::max({follow ? frameRadius : 0.5f * glm::length(hi - lo), o.size_hint * 0.5f, 1e-6f});
  std::vector<glm::vec3> centres(n, 0.5f * (lo + hi));
  if (follow) {
    for (int k = 0; k < n; ++k) centres[k] = 0.5f * (frameLo[k] + frameHi[k]);
  }
  std::vector<Camera> cams;
  for (int k = 0; k < n; ++k) cams.push_back(placeCamera(o, centres[k], radius));
  const float near = kNear * radius;

  // Light from above, over the camera's left shoulder; the shadow falls along it.
  const Camera& view = cams.front();
  const glm::vec3 toLight = glm::normalize(view.up * 1.6f + view.back * 0.6f - view.right * 0.5f + glm::vec3(0, 1.2f, 0));

  Picture pic;
  pic.width = o.width;
  pic.height = o.height;
  pic.background = {1.0f, 1.0f, 1.0f};
  const float panelW = static_cast<float>(o.width) / static_cast<float>(n);
  const float panelH = static_cast<float>(o.height);
  const float caption = std::max(16.0f, panelH * kCaptionShare);
  const float imageH = panelH - caption;
  const float margin = std::max(4.0f, 0.05f * std::min(panelW, imageH));

  // One 2D mapping for every panel (so the frames compare): fit the projected bounds of the
  // body, the targets and the marks over all frames.
  glm::vec2 plo(std::numeric_limits<float>::max()), phi(-std::numeric_limits<float>::max());
  for (int k = 0; k < n; ++k) {
    auto fit = [&](const glm::vec3& p) {
      const glm::vec3 v = cams[k].view(p);
      if (v.z > -near) return;
      const glm::vec2 q = cams[k].project(v);
      plo = glm::min(plo, q);
      phi = glm::max(phi, q);
    };
    for (const RenderTriangle& t : frames[k].triangles) {
      if (!fitted(t)) continue;
      for (const glm::vec3& p : t.p) fit(p);
    }
    for (const RenderMark& m : frames[k].marks) {
      if (m.line.empty()) fit(m.point);
      for (const glm::vec3& p : m.line) fit(p);
    }
  }
  if (!(phi.x > plo.x)) plo.x -= 1, phi.x += 1;
  if (!(phi.y > plo.y)) plo.y -= 1, phi.y += 1;
  const float scale = std::min((panelW - 2 * margin) / (phi.x - plo.x), (imageH - 2 * margin) / (phi.y - plo.y));
  const glm::vec2 mid = 0.5f * (plo + phi);

  std::vector<glm::vec3> poly, scratch;
  struct Drawn {
    float depth;
    int triangle;
  };
  std::vector<Drawn> order;
  const glm::vec3 shadowDir = -toLight;
  std::vector<RenderTriangle> pieces;
  std::vector<unsigned char> seeThroughObjects;  // per object id: it hides the body in this frame
  int maxLevel = 9;
  int objectIds = 0;
  for (const RenderFrame& f : frames) {
    for (const RenderTriangle& t : f.triangles) objectIds = std::max(objectIds, t.object + 1);
  }
  std::vector<std::pair<float, glm::vec2>> bodyPoints;
  const float longest = radius / 6.0f;
  // Halves a triangle across its longest edge until every edge is at most `longest` (at most
  // 9 levels: 512 pieces).
  std::vector<std::pair<RenderTriangle, int>> stack;
  auto split = [&](const RenderTriangle& t, std::vector<RenderTriangle>& out) {
    stack.clear();
    stack.emplace_back(t, 0);
    while (!stack.empty()) {
      auto [c, level] = stack.back();
      stack.pop_back();
      int e = 0;
      float best = -1;
      for (int i = 0; i < 3; ++i) {
        const float len = glm::distance(c.p[i], c.p[(i + 1) % 3]);
        if (len > best) best = len, e = i;
      }
      if (best <= longest || level >= maxLevel) {
        out.push_back(c);
        continue;
      }
      const glm::vec3 a = c.p[e], b = c.p[(e + 1) % 3], o = c.p[(e + 2) % 3], m = 0.5f * (a + b);
      RenderTriangle x = c, y = c;
      x.p[0] = a, x.p[1] = m, x.p[2] = o;
      y.p[0] = m, y.p[1] = b, y.p[2] = o;
      stack.emplace_back(x, level + 1);
      stack.emplace_back(y, level + 1);
    }
  };

  for (int k = 0; k < n; ++k) {
    const RenderFrame& f = frames[k];
    const Camera& cam = cams[k];
    const glm::vec3& centre = centres[k];
    const glm::vec2 origin(panelW * static_cast<float>(k), 0.0f);
    const glm::vec2 centre2(origin.x + 0.5f * panelW, 0.5f * imageH);
    auto toPixels = [&](const glm::vec2& q) { return centre2 + (q - mid) * scale; };
    Picture::Panel panel;
    panel.origin = origin;
    panel.size = {panelW, panelH};
    panel.image_min = glm::vec2(std::numeric_limits<float>::max());
    panel.image_max = glm::vec2(-std::numeric_limits<float>::max());

    Shape clip;
    clip.kind = Shape::kGroupBegin;
    clip.points = {origin, {panelW, imageH}};
    pic.shapes.push_back(clip);

    // Shapes from a world polygon: clipped at the near plane, projected.
    auto addPolygon = [&](std::initializer_list<glm::vec3> world, const glm::vec3& fill, float opacity, bool seam, bool track) {
      poly.clear();
      for (const glm::vec3& p : world) poly.push_back(cam.view(p));
      clipNear(poly, near, scratch);
      if (poly.size() < 3) return;
      Shape s;
      s.kind = Shape::kPolygon;
      for (const glm::vec3& v : poly) {
        s.points.push_back(toPixels(cam.project(v)));
        if (track) {
          panel.image_min = glm::min(panel.image_min, s.points.back());
          panel.image_max = glm::max(panel.image_max, s.points.back());
        }
      }
      s.fill = fill;
      s.opacity = opacity;
      if (seam && opacity >= 1.0f) {
        s.stroke = fill;
        s.stroke_width = 0.6f;
      }
      pic.shapes.push_back(std::move(s));
    };

    // The floor: a checkerboard around the view, a few tiles across the body's bounds.
    const float tile = niceStep(radius / 2.5f);
    const float reach = 2.2f * radius;
    const int x0 = static_cast<int>(std::floor((centre.x - reach) / tile)), x1 = static_cast<int>(std::ceil((centre.x + reach) / tile));
    const int z0 = static_cast<int>(std::floor((centre.z - reach) / tile)), z1 = static_cast<int>(std::ceil((centre.z + reach) / tile));
    for (int i = x0; i < x1; ++i) {
      for (int j = z0; j < z1; ++j) {
        const float ax = static_cast<float>(i) * tile, az = static_cast<float>(j) * tile, y = o.floor_y;
        const glm::vec3 c = ((i + j) & 1) ? glm::vec3(0.80f, 0.80f, 0.78f) : glm::vec3(0.70f, 0.71f, 0.70f);
        addPolygon({{ax, y, az}, {ax + tile, y, az}, {ax + tile, y, az + tile}, {ax, y, az + tile}}, srgb(c), 1.0f, true, false);
      }
    }

    // The body's shadow: its triangles flattened onto the floor along the light, in one
    // translucent group (overlaps do not darken twice).
    Shape shadow;
    shadow.kind = Shape::kGroupBegin;
    shadow.opacity = 0.28f;
    pic.shapes.push_back(shadow);
    for (const RenderTriangle& t : f.triangles) {
      if (t.role != RenderRole::kBody) continue;
      glm::vec3 q[3];
      for (int c = 0; c < 3; ++c) {
        const float h = t.p[c].y - o.floor_y;
        q[c] = t.p[c] + shadowDir * (h / -shadowDir.y);
        q[c].y = o.floor_y;
      }
      addPolygon({q[0], q[1], q[2]}, glm::vec3(0.18f, 0.18f, 0.2f), 1.0f, true, false);
    }
    Shape end;
    end.kind = Shape::kGroupEnd;
    pic.shapes.push_back(end);

    // Triangles far to near, lit. Large ones are split first: painter's order by centroid
    // depth is only right for pieces small against the distances between objects.
    pieces.clear();
    // At most about 2^18 pieces a frame: with many triangles, fewer splits each.
    maxLevel = 9;
    while (maxLevel > 0 && (f.triangles.size() << maxLevel) > (std::size_t{1} << 18)) --maxLevel;
    for (const RenderTriangle& t : f.triangles) split(t, pieces);
    order.clear();
    for (std::size_t i = 0; i < pieces.size(); ++i) {
      const RenderTriangle& t = pieces[i];
      const float z = (cam.view(t.p[0]).z + cam.view(t.p[1]).z + cam.view(t.p[2]).z) / 3.0f;
      order.push_back({z, static_cast<int>(i)});
    }
    std::stable_sort(order.begin(), order.end(), [](const Drawn& a, const Drawn& b) { return a.depth < b.depth; });
    // A piece hides the body where a body point (a triangle's corner or centre, at most 1024 of
    // them) lies inside it on the picture and farther from the camera than it.
    bodyPoints.clear();
    glm::vec2 bodyLo(std::numeric_limits<float>::max()), bodyHi(-std::numeric_limits<float>::max());
    for (const RenderTriangle& t : f.triangles) {
      if (t.role != RenderRole::kBody) continue;
      const glm::vec3 centroid = (t.p[0] + t.p[1] + t.p[2]) / 3.0f;
      for (const glm::vec3& p : {t.p[0], t.p[1], t.p[2], centroid}) {
        const glm::vec3 v = cam.view(p);
        if (v.z > -near) continue;
        bodyPoints.push_back({v.z, cam.project(v)});
        bodyLo = glm::min(bodyLo, bodyPoints.back().second);
        bodyHi = glm::max(bodyHi, bodyPoints.back().second);
      }
    }
    const std::size_t stride = std::max<std::size_t>(1, bodyPoints.size() / 1024);
    auto hidesBody = [&](const RenderTriangle& t) {
      if (t.role == RenderRole::kBody || bodyPoints.empty()) return false;
      glm::vec2 q[3];
      float nearest = -std::numeric_limits<float>::max();
      for (int c = 0; c < 3; ++c) {
        const glm::vec3 v = cam.view(t.p[c]);
        if (v.z > -near) return false;
        q[c] = cam.project(v);
        nearest = std::max(nearest, v.z);
      }
      const glm::vec2 lo2 = glm::min(q[0], glm::min(q[1], q[2])), hi2 = glm::max(q[0], glm::max(q[1], q[2]));
      if (lo2.x > bodyHi.x || hi2.x < bodyLo.x || lo2.y > bodyHi.y || hi2.y < bodyLo.y) return false;  // beside the body
      const float area = (q[1].x - q[0].x) * (q[2].y - q[0].y) - (q[2].x - q[0].x) * (q[1].y - q[0].y);
      if (!(std::fabs(area) > 0)) return false;
      for (std::size_t i = 0; i < bodyPoints.size(); i += stride) {
        const auto& [z, p] = bodyPoints[i];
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
    };
    // An object (or, without one, a piece) that hides some of the body turns see-through whole.
    seeThroughObjects.assign(static_cast<std::size_t>(objectIds), 0);
    for (const Drawn& d : order) {
      const RenderTriangle& t = pieces[d.triangle];
      if (t.object >= 0 && !seeThroughObjects[t.object] && hidesBody(t)) seeThroughObjects[t.object] = 1;
    }
    for (const Drawn& d : order) {
      const RenderTriangle& t = pieces[d.triangle];
      glm::vec3 normal = glm::cross(t.p[1] - t.p[0], t.p[2] - t.p[0]);
      const float area = glm::length(normal);
      if (!(area > 0)) continue;
      normal /= area;
      const glm::vec3 toEye = glm::normalize(cam.eye - (t.p[0] + t.p[1] + t.p[2]) / 3.0f);
      if (glm::dot(normal, toEye) < 0) normal = -normal;  // two-sided
      const float light = 0.32f + 0.68f * std::max(0.0f, glm::dot(normal, toLight));
      const bool seeThrough = t.role != RenderRole::kBody &&
                              (t.object >= 0 ? seeThroughObjects[t.object] != 0 : hidesBody(t));
      addPolygon({t.p[0], t.p[1], t.p[2]}, srgb(t.colour * light), seeThrough ? kSeeThrough : 1.0f, true, t.role == RenderRole::kBody);
    }

    // Marks over the picture.
    for (const RenderMark& m : f.marks) {
      Shape s;
      s.stroke = m.colour;
      s.fill = m.colour;
      s.stroke_width = std::max(1.5f, 0.006f * imageH);
      glm::vec2 labelAt;
      if (m.line.size() >= 2) {
        s.kind = Shape::kPolyline;
        for (const glm::vec3& p : m.line) {
          const glm::vec3 v = cam.view(p);
          if (v.z <= -near) s.points.push_back(toPixels(cam.project(v)));
        }
        if (s.points.size() < 2) continue;
        labelAt = s.points.back();
      } else {
        const glm::vec3 v = cam.view(m.point);
        if (v.z > -near) continue;
        s.kind = Shape::kCircle;
        s.points = {toPixels(cam.project(v))};
        s.radius = std::max(5.0f, 0.03f * imageH);
        labelAt = s.points[0] + glm::vec2(s.radius + 3.0f, -s.radius);
      }
      pic.shapes.push_back(s);
      if (!m.label.empty()) {
        Shape text;
        text.kind = Shape::kText;
        text.points = {labelAt + glm::vec2(3.0f, -3.0f)};
        text.fill = m.colour;
        text.font_size = std::max(9.0f, 0.035f * imageH);
        text.bold = true;
        text.text = m.label;
        pic.shapes.push_back(text);
      }
    }
    if (k == 0 && !o.title.empty()) {
      Shape title;
      title.kind = Shape::kText;
      title.points = {origin + glm::vec2(margin, margin + std::max(10.0f, 0.04f * imageH))};
      title.fill = {0.15f, 0.15f, 0.18f};
      title.font_size = std::max(10.0f, 0.04f * imageH);
      title.bold = true;
      title.text = o.title;
      pic.shapes.push_back(title);
    }
    pic.shapes.push_back(end);

    // The caption band and the panel's right edge.
    Shape band;
    band.kind = Shape::kPolygon;
    band.points = {{origin.x, imageH}, {origin.x + panelW, imageH}, {origin.x + panelW, panelH}, {origin.x, panelH}};
    band.fill = f.highlight ? glm::vec3(1.0f, 0.93f, 0.80f) : glm::vec3(0.96f, 0.96f, 0.96f);
    pic.shapes.push_back(band);
    Shape text;
    text.kind = Shape::kText;
    text.centred = true;
    text.font_size = std::clamp(caption * 0.42f, 9.0f, panelW / 14.0f);
    text.points = {{origin.x + 0.5f * panelW, imageH + 0.5f * caption + 0.36f * text.font_size}};
    text.fill = f.highlight ? glm::vec3(0.65f, 0.2f, 0.05f) : glm::vec3(0.2f, 0.2f, 0.22f);
    text.bold = f.highlight;
    text.text = "frame " + std::to_string(f.frame) + "  " + fmt("%.2f s", f.time_s) + (f.note.empty() ? "" : "  " + f.note);
    pic.shapes.push_back(text);
    if (k + 1 < n) {
      Shape edge;
      edge.kind = Shape::kPolyline;
      edge.points = {{origin.x + panelW, 0.0f}, {origin.x + panelW, panelH}};
      edge.stroke = {0.75f, 0.75f, 0.75f};
      edge.stroke_width = 1.0f;
      pic.shapes.push_back(edge);
    }
    pic.panels.push_back(panel);
  }
  return pic;
}

std::string pictureSvg(const Picture& pic) {
  std::string out;
  out.reserve(pic.shapes.size() * 90 + 512);
  out += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out += "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + std::to_string(pic.width) + "\" height=\"" + std::to_string(pic.height) +
         "\" viewBox=\"0 0 " + std::to_string(pic.width) + " " + std::to_string(pic.height) + "\">\n";
  out += "<rect width=\"100%\" height=\"100%\" fill=\"" + hex(pic.background) + "\"/>\n";
  int clips = 0;
  char buf[64];
  auto point = [&](const glm::vec2& p) {
    std::snprintf(buf, sizeof buf, "%.1f,%.1f ", p.x, p.y);
    out += buf;
  };
  for (const Shape& s : pic.shapes) {
    switch (s.kind) {
      case Shape::kGroupBegin:
        if (s.points.size() == 2) {
          const std::string id = "panel" + std::to_string(clips++);
          out += "<clipPath id=\"" + id + "\"><rect x=\"" + fmt("%.1f", s.points[0].x) + "\" y=\"" + fmt("%.1f", s.points[0].y) + "\" width=\"" +
                 fmt("%.1f", s.points[1].x) + "\" height=\"" + fmt("%.1f", s.points[1].y) + "\"/></clipPath>\n";
          out += "<g clip-path=\"url(#" + id + ")\"" + (s.opacity < 1 ? " opacity=\"" + fmt("%.3g", s.opacity) + "\"" : "") + ">\n";
        } else {
          out += "<g" + (s.opacity < 1 ? " opacity=\"" + fmt("%.3g", s.opacity) + "\"" : std::string()) + ">\n";
        }
        break;
      case Shape::kGroupEnd: out += "</g>\n"; break;
      case Shape::kPolygon:
        out += "<polygon points=\"";
        for (const glm::vec2& p : s.points) point(p);
        out.back() = '"';
        out += " fill=\"" + hex(s.fill) + "\"";
        if (s.opacity < 1) out += " fill-opacity=\"" + fmt("%.3g", s.opacity) + "\"";
        if (s.stroke_width > 0) out += " stroke=\"" + hex(s.stroke) + "\" stroke-width=\"" + fmt("%.2g", s.stroke_width) + "\" stroke-linejoin=\"round\"";
        out += "/>\n";
        break;
      case Shape::kPolyline:
        out += "<polyline points=\"";
        for (const glm::vec2& p : s.points) point(p);
        out.back() = '"';
        out += " fill=\"none\" stroke=\"" + hex(s.stroke) + "\" stroke-width=\"" + fmt("%.2g", s.stroke_width) + "\" stroke-linecap=\"round\"/>\n";
        break;
      case Shape::kCircle:
        out += "<circle cx=\"" + fmt("%.1f", s.points[0].x) + "\" cy=\"" + fmt("%.1f", s.points[0].y) + "\" r=\"" + fmt("%.1f", s.radius) +
               "\" fill=\"none\" stroke=\"" + hex(s.stroke) + "\" stroke-width=\"" + fmt("%.2g", s.stroke_width) + "\"/>\n";
        break;
      case Shape::kText:
        out += "<text x=\"" + fmt("%.1f", s.points[0].x) + "\" y=\"" + fmt("%.1f", s.points[0].y) + "\" font-family=\"DejaVu Sans, Helvetica, Arial, sans-serif\" font-size=\"" +
               fmt("%.1f", s.font_size) + "\" fill=\"" + hex(s.fill) + "\"" + (s.bold ? " font-weight=\"bold\"" : "") +
               (s.centred ? " text-anchor=\"middle\"" : "") + ">" + escapeXml(s.text) + "</text>\n";
        break;
    }
  }
  out += "</svg>\n";
  return out;
}

namespace {
cairo_status_t appendPng(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}
}  // namespace

std::string picturePng(const Picture& pic) {
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, pic.width, pic.height);
  cairo_t* cr = cairo_create(surface);
  auto fail = [&](const char* what) {
    const std::string why = cairo_status_to_string(cairo_status(cr));
    cairo_destroy(cr);
    cairo_surface_destroy(surface);
    throw std::runtime_error(std::string("cairo: ") + what + ": " + why);
  };
  if (cairo_status(cr) != CAIRO_STATUS_SUCCESS) fail("cannot make the image");
  cairo_set_source_rgb(cr, pic.background.x, pic.background.y, pic.background.z);
  cairo_paint(cr);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  std::vector<float> groupOpacity;
  for (const Shape& s : pic.shapes) {
    switch (s.kind) {
      case Shape::kGroupBegin:
        cairo_save(cr);
        if (s.points.size() == 2) {
          cairo_rectangle(cr, s.points[0].x, s.points[0].y, s.points[1].x, s.points[1].y);
          cairo_clip(cr);
        }
        cairo_push_group(cr);
        groupOpacity.push_back(s.opacity);
        break;
      case Shape::kGroupEnd:
        if (groupOpacity.empty()) break;
        cairo_pop_group_to_source(cr);
        cairo_paint_with_alpha(cr, groupOpacity.back());
        groupOpacity.pop_back();
        cairo_restore(cr);
        break;
      case Shape::kPolygon:
        if (s.points.size() < 3) break;
        cairo_new_path(cr);
        cairo_move_to(cr, s.points[0].x, s.points[0].y);
        for (std::size_t i = 1; i < s.points.size(); ++i) cairo_line_to(cr, s.points[i].x, s.points[i].y);
        cairo_close_path(cr);
        cairo_set_source_rgba(cr, s.fill.x, s.fill.y, s.fill.z, s.opacity);
        if (s.stroke_width > 0) {
          cairo_fill_preserve(cr);
          cairo_set_source_rgba(cr, s.stroke.x, s.stroke.y, s.stroke.z, s.opacity);
          cairo_set_line_width(cr, s.stroke_width);
          cairo_stroke(cr);
        } else {
          cairo_fill(cr);
        }
        break;
      case Shape::kPolyline:
        if (s.points.size() < 2) break;
        cairo_new_path(cr);
        cairo_move_to(cr, s.points[0].x, s.points[0].y);
        for (std::size_t i = 1; i < s.points.size(); ++i) cairo_line_to(cr, s.points[i].x, s.points[i].y);
        cairo_set_source_rgb(cr, s.stroke.x, s.stroke.y, s.stroke.z);
        cairo_set_line_width(cr, s.stroke_width);
        cairo_stroke(cr);
        break;
      case Shape::kCircle:
        cairo_new_path(cr);
        cairo_arc(cr, s.points[0].x, s.points[0].y, s.radius, 0, 2 * M_PI);
        cairo_set_source_rgb(cr, s.stroke.x, s.stroke.y, s.stroke.z);
        cairo_set_line_width(cr, s.stroke_width);
        cairo_stroke(cr);
        break;
      case Shape::kText: {
        const std::string shownText = validUtf8(s.text, true);  // cairo draws nothing after invalid UTF-8
        cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, s.bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
        cairo_set_font_size(cr, s.font_size);
        double x = s.points[0].x;
        if (s.centred) {
          cairo_text_extents_t e;
          cairo_text_extents(cr, shownText.c_str(), &e);
          x -= e.x_advance / 2;
        }
        cairo_move_to(cr, x, s.points[0].y);
        cairo_set_source_rgb(cr, s.fill.x, s.fill.y, s.fill.z);
        cairo_show_text(cr, shownText.c_str());
        break;
      }
    }
  }
  if (cairo_status(cr) != CAIRO_STATUS_SUCCESS) fail("drawing failed");
  std::string png;
  cairo_surface_flush(surface);
  if (cairo_surface_write_to_png_stream(surface, appendPng, &png) != CAIRO_STATUS_SUCCESS) fail("cannot encode the PNG");
  cairo_destroy(cr);
  cairo_surface_destroy(surface);
  return png;
}

}  // namespace kine::formats
