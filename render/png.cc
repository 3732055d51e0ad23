#include "render/png.h"

#include <cmath>
#include <stdexcept>

#include <cairo.h>

#include "formats/text.h"

namespace kine::render {

namespace {

cairo_status_t appendPng(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

void path(cairo_t* cr, const Shape& s) {
  cairo_new_path(cr);
  cairo_move_to(cr, s.points[0].x, s.points[0].y);
  for (std::size_t i = 1; i < s.points.size(); ++i) cairo_line_to(cr, s.points[i].x, s.points[i].y);
}

// Strokes the current path as `s` says; a sharp or dashed stroke sets cairo back to round and solid.
void stroke(cairo_t* cr, const Shape& s, cairo_line_join_t sharpJoin, cairo_line_cap_t sharpCap) {
  if (s.opacity < 1) cairo_set_source_rgba(cr, s.stroke.x, s.stroke.y, s.stroke.z, s.opacity);
  else cairo_set_source_rgb(cr, s.stroke.x, s.stroke.y, s.stroke.z);
  cairo_set_line_width(cr, s.stroke_width);
  if (!s.round) cairo_set_line_join(cr, sharpJoin), cairo_set_line_cap(cr, sharpCap);
  if (!s.dash.empty()) {
    std::vector<double> dash(s.dash.begin(), s.dash.end());
    cairo_set_dash(cr, dash.data(), static_cast<int>(dash.size()), 0);
  }
  cairo_stroke(cr);
  if (!s.round) cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND), cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  if (!s.dash.empty()) cairo_set_dash(cr, nullptr, 0, 0);
}

void polygon(cairo_t* cr, const Shape& s) {
  if (s.points.size() < 3) return;
  path(cr, s);
  cairo_close_path(cr);
  if (!s.filled) {
    if (s.stroke_width > 0) stroke(cr, s, CAIRO_LINE_JOIN_MITER, CAIRO_LINE_CAP_BUTT);
    return;
  }
  cairo_set_source_rgba(cr, s.fill.x, s.fill.y, s.fill.z, s.opacity);
  if (s.stroke_width > 0 && s.round && s.dash.empty()) {
    // The filmstrip's seams: the stroke at the fill's opacity.
    cairo_fill_preserve(cr);
    cairo_set_source_rgba(cr, s.stroke.x, s.stroke.y, s.stroke.z, s.opacity);
    cairo_set_line_width(cr, s.stroke_width);
    cairo_stroke(cr);
  } else if (s.stroke_width > 0) {
    cairo_fill_preserve(cr);
    stroke(cr, s, CAIRO_LINE_JOIN_MITER, CAIRO_LINE_CAP_BUTT);
  } else {
    cairo_fill(cr);
  }
}

void polyline(cairo_t* cr, const Shape& s) {
  if (s.points.size() < 2) return;
  path(cr, s);
  // A round stroke keeps cairo's round joins and caps; a sharp one takes SVG's defaults (miter, butt).
  stroke(cr, s, CAIRO_LINE_JOIN_MITER, CAIRO_LINE_CAP_BUTT);
}

void circle(cairo_t* cr, const Shape& s) {
  cairo_new_path(cr);
  cairo_arc(cr, s.points[0].x, s.points[0].y, s.radius, 0, 2 * M_PI);
  if (s.filled) {
    cairo_set_source_rgba(cr, s.fill.x, s.fill.y, s.fill.z, s.opacity);
    if (s.stroke_width > 0) cairo_fill_preserve(cr);
    else cairo_fill(cr);
  }
  if (s.stroke_width > 0) stroke(cr, s, CAIRO_LINE_JOIN_MITER, CAIRO_LINE_CAP_BUTT);
}

void text(cairo_t* cr, const Shape& s, const std::string& family) {
  const std::string shownText = formats::validUtf8(s.text, true);  // cairo draws nothing after invalid UTF-8
  cairo_select_font_face(cr, family.c_str(), CAIRO_FONT_SLANT_NORMAL, s.bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, s.font_size);
  double x = s.points[0].x, y = s.points[0].y;
  if (s.rotation_degrees != 0) {
    cairo_save(cr);
    cairo_translate(cr, x, y);
    cairo_rotate(cr, s.rotation_degrees * M_PI / 180.0);
    x = y = 0;
  }
  if (s.align != Shape::kStart) {
    cairo_text_extents_t e;
    cairo_text_extents(cr, shownText.c_str(), &e);
    x -= s.align == Shape::kMiddle ? e.x_advance / 2 : e.x_advance;
  }
  cairo_move_to(cr, x, y);
  cairo_set_source_rgb(cr, s.fill.x, s.fill.y, s.fill.z);
  cairo_show_text(cr, shownText.c_str());
  if (s.rotation_degrees != 0) cairo_restore(cr);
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
  const std::string family = pic.font_family.substr(0, pic.font_family.find(','));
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
      case Shape::kPolygon: polygon(cr, s); break;
      case Shape::kPolyline: polyline(cr, s); break;
      case Shape::kCircle: circle(cr, s); break;
      case Shape::kText: text(cr, s, family); break;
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

}  // namespace kine::render
