#include "render/filmstrip.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

namespace kine::render {

namespace {

constexpr float kNear = 0.02f;  // in units of the fitted radius
constexpr float kCaptionShare = 0.09f;

bool finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

// Refuses what cannot be drawn; says whether every triangle is scenery (then scenery is framed).
bool checkFrames(const std::vector<Frame>& frames) {
  bool onlyScenery = true;
  std::size_t total = 0;
  for (const Frame& f : frames) total += f.triangles.size();
  if (total > kMaxTriangles) {
    throw std::invalid_argument("render: expected at most " + std::to_string(kMaxTriangles) + " triangles over the frames drawn, found " +
                                std::to_string(total) + " (draw fewer frames)");
  }
  for (const Frame& f : frames) {
    for (const Triangle& t : f.triangles) {
      for (const glm::vec3& p : t.p) {
        if (!finite(p)) throw std::invalid_argument("render: expected finite points, found one in frame " + std::to_string(f.frame));
      }
      onlyScenery = onlyScenery && t.role == Role::kScenery;
    }
  }
  return onlyScenery;
}

// Bounds of what the camera must show: the body and its targets (scenery only when there is
// nothing else), per frame and over every frame, down to the floor.
struct Bounds {
  std::vector<glm::vec3> frame_lo, frame_hi;
  glm::vec3 lo{0.0f}, hi{0.0f};
};

Bounds boundsOf(const std::vector<Frame>& frames, const FilmstripOptions& o, bool onlyScenery) {
  const int n = static_cast<int>(frames.size());
  const glm::vec3 none(std::numeric_limits<float>::max());
  Bounds b;
  b.lo = none, b.hi = -none;
  b.frame_lo.assign(n, none), b.frame_hi.assign(n, -none);
  for (int k = 0; k < n; ++k) {
    glm::vec3& lo = b.frame_lo[k];
    glm::vec3& hi = b.frame_hi[k];
    for (const Triangle& t : frames[k].triangles) {
      if (!(onlyScenery || t.role != Role::kScenery)) continue;
      for (const glm::vec3& p : t.p) lo = glm::min(lo, p), hi = glm::max(hi, p);
    }
    for (const Mark& m : frames[k].marks) {
      if (m.line.empty()) lo = glm::min(lo, m.point), hi = glm::max(hi, m.point);
      for (const glm::vec3& p : m.line) lo = glm::min(lo, p), hi = glm::max(hi, p);
    }
    if (lo.x > hi.x) lo = hi = glm::vec3(0.0f, o.floor_y, 0.0f);
    lo.y = std::min(lo.y, o.floor_y);
    b.lo = glm::min(b.lo, lo);
    b.hi = glm::max(b.hi, hi);
  }
  return b;
}

// The cameras of the frames. A motion that travels further than the body is tall is followed:
// each frame's camera is the same view moved with the body, so the body stays large;
// otherwise one camera shows every frame, and they compare.
struct Framing {
  std::vector<Camera> cameras;
  std::vector<glm::vec3> centres;
  float radius = 0.0f;
};

Framing frameCameras(const Bounds& b, const FilmstripOptions& o) {
  const int n = static_cast<int>(b.frame_lo.size());
  float tall = o.size_hint, travel = 0, frameRadius = 0;
  for (int k = 0; k < n; ++k) {
    tall = std::max(tall, b.frame_hi[k].y - o.floor_y);
    frameRadius = std::max(frameRadius, 0.5f * glm::length(b.frame_hi[k] - b.frame_lo[k]));
    for (int l = 0; l < k; ++l) {
      const glm::vec3 d = 0.5f * (b.frame_lo[k] + b.frame_hi[k] - b.frame_lo[l] - b.frame_hi[l]);
      travel = std::max(travel, std::hypot(d.x, d.z));
    }
  }
  const bool follow = travel > 0.75f * tall;
  Framing f;
  f.radius = std::max({follow ? frameRadius : 0.5f * glm::length(b.hi - b.lo), o.size_hint * 0.5f, 1e-6f});
  f.centres.assign(n, 0.5f * (b.lo + b.hi));
  if (follow) {
    for (int k = 0; k < n; ++k) f.centres[k] = 0.5f * (b.frame_lo[k] + b.frame_hi[k]);
  }
  for (int k = 0; k < n; ++k) f.cameras.push_back(placeCamera(o.view, o.heading, f.centres[k], f.radius));
  return f;
}

struct Layout {
  float panel_w, panel_h, caption, image_h, margin;
};

Layout layoutOf(const FilmstripOptions& o, int n) {
  Layout l;
  l.panel_w = static_cast<float>(o.width) / static_cast<float>(n);
  l.panel_h = static_cast<float>(o.height);
  l.caption = std::max(16.0f, l.panel_h * kCaptionShare);
  l.image_h = l.panel_h - l.caption;
  l.margin = std::max(4.0f, 0.05f * std::min(l.panel_w, l.image_h));
  return l;
}

// One 2D mapping for every panel (so the frames compare): fit the projected bounds of the
// body, the targets and the marks over all frames. Sets `mid` and `scale` of `view`.
void fitMapping(const std::vector<Frame>& frames, const Framing& framing, float near, bool onlyScenery, const Layout& l, PanelView& view) {
  glm::vec2 plo(std::numeric_limits<float>::max()), phi(-std::numeric_limits<float>::max());
  for (std::size_t k = 0; k < frames.size(); ++k) {
    auto fit = [&](const glm::vec3& p) {
      const glm::vec3 v = framing.cameras[k].view(p);
      if (v.z > -near) return;
      const glm::vec2 q = framing.cameras[k].project(v);
      plo = glm::min(plo, q);
      phi = glm::max(phi, q);
    };
    for (const Triangle& t : frames[k].triangles) {
      if (!(onlyScenery || t.role != Role::kScenery)) continue;
      for (const glm::vec3& p : t.p) fit(p);
    }
    for (const Mark& m : frames[k].marks) {
      if (m.line.empty()) fit(m.point);
      for (const glm::vec3& p : m.line) fit(p);
    }
  }
  if (!(phi.x > plo.x)) plo.x -= 1, phi.x += 1;
  if (!(phi.y > plo.y)) plo.y -= 1, phi.y += 1;
  view.scale = std::min((l.panel_w - 2 * l.margin) / (phi.x - plo.x), (l.image_h - 2 * l.margin) / (phi.y - plo.y));
  view.mid = 0.5f * (plo + phi);
}

// The marks over a panel's picture, each with its label.
void drawMarks(const PanelView& view, const std::vector<Mark>& marks, float imageH, std::vector<Shape>& out) {
  for (const Mark& m : marks) {
    Shape s;
    s.stroke = m.colour;
    s.fill = m.colour;
    s.filled = false;
    s.stroke_width = std::max(1.5f, 0.006f * imageH);
    glm::vec2 labelAt;
    if (m.line.size() >= 2) {
      s.kind = Shape::kPolyline;
      for (const glm::vec3& p : m.line) {
        const glm::vec3 v = view.camera.view(p);
        if (v.z <= -view.near) {
          labelAt = view.toPixels(view.camera.project(v));
          s.points.emplace_back(labelAt);
        }
      }
      if (s.points.size() < 2) continue;
    } else {
      const glm::vec3 v = view.camera.view(m.point);
      if (v.z > -view.near) continue;
      s.kind = Shape::kCircle;
      const glm::vec2 at = view.toPixels(view.camera.project(v));
      s.points = {glm::dvec2(at)};
      s.radius = std::max(5.0f, 0.03f * imageH);
      labelAt = at + glm::vec2(s.radius + 3.0f, -s.radius);
    }
    out.push_back(s);
    if (!m.label.empty()) {
      Shape text;
      text.kind = Shape::kText;
      text.points = {glm::dvec2(labelAt + glm::vec2(3.0f, -3.0f))};
      text.fill = m.colour;
      text.font_size = std::max(9.0f, 0.035f * imageH);
      text.bold = true;
      text.text = m.label;
      out.push_back(text);
    }
  }
}

// The caption band under a panel, and the panel's right edge unless it is the last.
void drawCaption(const Frame& f, const glm::vec2& origin, const Layout& l, bool last, std::vector<Shape>& out) {
  const float panelW = l.panel_w, panelH = l.panel_h, imageH = l.image_h, caption = l.caption;
  Shape band;
  band.kind = Shape::kPolygon;
  band.points = {glm::dvec2(origin.x, imageH), glm::dvec2(origin.x + panelW, imageH), glm::dvec2(origin.x + panelW, panelH),
                 glm::dvec2(origin.x, panelH)};
  band.fill = f.highlight ? glm::vec3(1.0f, 0.93f, 0.80f) : glm::vec3(0.96f, 0.96f, 0.96f);
  out.push_back(band);
  Shape text;
  text.kind = Shape::kText;
  text.align = Shape::kMiddle;
  text.font_size = std::clamp(caption * 0.42f, 9.0f, panelW / 14.0f);
  text.points = {glm::dvec2(origin.x + 0.5f * panelW, imageH + 0.5f * caption + 0.36f * text.font_size)};
  text.fill = f.highlight ? glm::vec3(0.65f, 0.2f, 0.05f) : glm::vec3(0.2f, 0.2f, 0.22f);
  text.bold = f.highlight;
  text.text = "frame " + std::to_string(f.frame) + "  " + fmt("%.2f s", f.time_s) + (f.note.empty() ? "" : "  " + f.note);
  out.push_back(text);
  if (!last) {
    Shape edge;
    edge.kind = Shape::kPolyline;
    edge.points = {glm::dvec2(origin.x + panelW, 0.0f), glm::dvec2(origin.x + panelW, panelH)};
    edge.stroke = {0.75f, 0.75f, 0.75f};
    edge.stroke_width = 1.0f;
    out.push_back(edge);
  }
}

}  // namespace

void validate(const FilmstripOptions& o) {
  if (o.width < 64 || o.width > 16384) throw std::invalid_argument("render width: expected 64 to 16384 pixels, got " + std::to_string(o.width));
  if (o.height < 64 || o.height > 16384) throw std::invalid_argument("render height: expected 64 to 16384 pixels, got " + std::to_string(o.height));
  if (!finite(o.heading) || std::hypot(o.heading.x, o.heading.z) < 1e-6f) {
    throw std::invalid_argument("render heading: expected a direction along the floor, got one without");
  }
  if (!std::isfinite(o.floor_y) || !std::isfinite(o.size_hint) || o.size_hint < 0) {
    throw std::invalid_argument("render floor and size: expected finite values, the size at least 0");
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

Filmstrip renderFilmstrip(const std::vector<Frame>& frames, const FilmstripOptions& o) {
  validate(o);
  if (frames.empty()) throw std::invalid_argument("render: expected at least one frame, got none");
  const int n = static_cast<int>(frames.size());
  const bool onlyScenery = checkFrames(frames);
  const Framing framing = frameCameras(boundsOf(frames, o, onlyScenery), o);
  const float radius = framing.radius;
  const float near = kNear * radius;

  // Light from above, over the camera's left shoulder; the shadow falls along it.
  const Camera& first = framing.cameras.front();
  const glm::vec3 toLight = glm::normalize(first.up * 1.6f + first.back * 0.6f - first.right * 0.5f + glm::vec3(0, 1.2f, 0));

  Filmstrip strip;
  Picture& pic = strip.picture;
  pic.width = o.width;
  pic.height = o.height;
  pic.background = {1.0f, 1.0f, 1.0f};
  const Layout l = layoutOf(o, n);
  PanelView view;
  view.near = near;
  fitMapping(frames, framing, near, onlyScenery, l, view);

  int objectIds = 0;
  for (const Frame& f : frames) {
    for (const Triangle& t : f.triangles) objectIds = std::max(objectIds, t.object + 1);
  }
  const float longest = radius / 6.0f;
  PanelRaster raster;
  for (int k = 0; k < n; ++k) {
    const Frame& f = frames[k];
    view.camera = framing.cameras[k];
    const glm::vec2 origin(l.panel_w * static_cast<float>(k), 0.0f);
    view.centre = glm::vec2(origin.x + 0.5f * l.panel_w, 0.5f * l.image_h);
    raster.resetBounds();

    Shape clip;
    clip.kind = Shape::kGroupBegin;
    clip.points = {glm::dvec2(origin), glm::dvec2(l.panel_w, l.image_h)};
    pic.shapes.push_back(clip);
    raster.floor(view, framing.centres[k], radius, o.floor_y, pic.shapes);
    raster.shadow(view, f.triangles, toLight, o.floor_y, pic.shapes);
    raster.triangles(view, f.triangles, toLight, longest, objectIds, pic.shapes);
    drawMarks(view, f.marks, l.image_h, pic.shapes);
    if (k == 0 && !o.title.empty()) {
      Shape title;
      title.kind = Shape::kText;
      title.points = {glm::dvec2(origin + glm::vec2(l.margin, l.margin + std::max(10.0f, 0.04f * l.image_h)))};
      title.fill = {0.15f, 0.15f, 0.18f};
      title.font_size = std::max(10.0f, 0.04f * l.image_h);
      title.bold = true;
      title.text = o.title;
      pic.shapes.push_back(title);
    }
    Shape end;
    end.kind = Shape::kGroupEnd;
    pic.shapes.push_back(end);
    drawCaption(f, origin, l, k + 1 == n, pic.shapes);

    Filmstrip::Panel panel;
    panel.origin = origin;
    panel.size = {l.panel_w, l.panel_h};
    panel.image_min = raster.body_min;
    panel.image_max = raster.body_max;
    strip.panels.push_back(panel);
  }
  return strip;
}

}  // namespace kine::render
