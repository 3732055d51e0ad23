// The picture model every drawing of kine goes through: a list of 2D shapes in pixels, in the
// order drawn, with their colours. The filmstrip (render/filmstrip.h) and the learning curve
// (render/curve_plot.h) build one; render/svg.h writes it as SVG text and render/png.h, through
// cairo, as a PNG, so that both files of one picture show the same thing.
#pragma once

#include <string>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace kine::render {

// A 2D shape in pixels (origin top left, y down). Colours are sRGB 0..1.
struct Shape {
  enum Kind { kPolygon, kPolyline, kCircle, kText, kGroupBegin, kGroupEnd } kind = kPolygon;
  enum Align { kStart, kMiddle, kEnd };  // where a text's anchor is along it
  // polygon corners, polyline points; circle centre; text anchor (baseline); for a group, an
  // optional clip rectangle as {origin, size}
  std::vector<glm::dvec2> points;
  glm::vec3 fill{0.0f};           // polygon and circle inside (when `filled`), text colour
  glm::vec3 stroke{0.0f};         // outline of a polygon or circle, the polyline itself
  bool filled = true;             // polygon and circle: painted inside with `fill`
  float opacity = 1.0f;           // a shape's fill and stroke; a group's whole content
  float stroke_width = 0.0f;      // 0: no outline (a polyline is always stroked)
  std::vector<float> dash;        // stroke: on and off lengths in pixels; empty: solid
  bool round = true;              // stroke: round joins (polygon) and caps (polyline); else sharp
  float radius = 0.0f;            // circle
  float font_size = 0.0f;         // text, pixels
  bool bold = false;
  Align align = kStart;
  float rotation_degrees = 0.0f;  // text, about its anchor, clockwise on the picture
  std::string text;
};

struct Picture {
  int width = 0;
  int height = 0;
  glm::vec3 background{1.0f};     // sRGB
  // Every text's font, a CSS font list; cairo takes its first family.
  std::string font_family = "DejaVu Sans, Helvetica, Arial, sans-serif";
  std::vector<Shape> shapes;
};

}  // namespace kine::render
