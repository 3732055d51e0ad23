#include "render/svg.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "formats/text.h"

namespace kine::render {

namespace {

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

std::string hex(const glm::vec3& c) {
  char buf[8];
  auto b = [](float v) { return static_cast<int>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f)); };
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", b(c.x), b(c.y), b(c.z));
  return buf;
}

// Text inside an element: valid UTF-8 without the control characters XML forbids, and the
// five characters XML reserves escaped.
std::string escapeXml(const std::string& text) {
  const std::string s = formats::validUtf8(text, true);
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    if (c == '&') out += "&amp;";
    else if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '"') out += "&quot;";
    else if (c == '\'') out += "&apos;";
    else out += c;
  }
  return out;
}

class SvgWriter {
 public:
  explicit SvgWriter(const Picture& pic) : pic_(pic) { out_.reserve(pic.shapes.size() * 90 + 512); }

  std::string write() {
    out_ += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
    out_ += "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + std::to_string(pic_.width) + "\" height=\"" +
            std::to_string(pic_.height) + "\" viewBox=\"0 0 " + std::to_string(pic_.width) + " " + std::to_string(pic_.height) + "\">\n";
    out_ += "<rect width=\"100%\" height=\"100%\" fill=\"" + hex(pic_.background) + "\"/>\n";
    for (const Shape& s : pic_.shapes) {
      switch (s.kind) {
        case Shape::kGroupBegin: groupBegin(s); break;
        case Shape::kGroupEnd: out_ += "</g>\n"; break;
        case Shape::kPolygon:
          out_ += "<polygon points=\"";
          points(s);
          paint(s, s.filled, "stroke-linejoin");
          break;
        case Shape::kPolyline:
          out_ += "<polyline points=\"";
          points(s);
          paint(s, false, "stroke-linecap");
          break;
        case Shape::kCircle:
          out_ += "<circle cx=\"" + fmt("%.1f", s.points[0].x) + "\" cy=\"" + fmt("%.1f", s.points[0].y) + "\" r=\"" + fmt("%.1f", s.radius) + "\"";
          paint(s, s.filled, nullptr);
          break;
        case Shape::kText: text(s); break;
      }
    }
    out_ += "</svg>\n";
    return std::move(out_);
  }

 private:
  void groupBegin(const Shape& s) {
    const std::string opacity = s.opacity < 1 ? " opacity=\"" + fmt("%.3g", s.opacity) + "\"" : std::string();
    if (s.points.size() == 2) {
      const std::string id = "panel" + std::to_string(clips_++);
      out_ += "<clipPath id=\"" + id + "\"><rect x=\"" + fmt("%.1f", s.points[0].x) + "\" y=\"" + fmt("%.1f", s.points[0].y) + "\" width=\"" +
              fmt("%.1f", s.points[1].x) + "\" height=\"" + fmt("%.1f", s.points[1].y) + "\"/></clipPath>\n";
      out_ += "<g clip-path=\"url(#" + id + ")\"" + opacity + ">\n";
    } else {
      out_ += "<g" + opacity + ">\n";
    }
  }

  // "x,y x,y ...", closing the attribute.
  void points(const Shape& s) {
    char buf[64];
    for (const glm::dvec2& p : s.points) {
      std::snprintf(buf, sizeof buf, "%.1f,%.1f ", p.x, p.y);
      out_ += buf;
    }
    if (s.points.empty()) out_ += '"';
    else out_.back() = '"';
  }

  // The fill and the stroke, then the end of the element. `roundAttribute`: how this element
  // says its stroke is round (joins or caps), or nullptr.
  void paint(const Shape& s, bool filled, const char* roundAttribute) {
    out_ += " fill=\"" + (filled ? hex(s.fill) : std::string("none")) + "\"";
    if (filled && s.opacity < 1) out_ += " fill-opacity=\"" + fmt("%.3g", s.opacity) + "\"";
    if (s.stroke_width > 0) {
      out_ += " stroke=\"" + hex(s.stroke) + "\"";
      if (s.opacity < 1) out_ += " stroke-opacity=\"" + fmt("%.3g", s.opacity) + "\"";
      out_ += " stroke-width=\"" + fmt("%.2g", s.stroke_width) + "\"";
      if (!s.dash.empty()) {
        out_ += " stroke-dasharray=\"";
        for (std::size_t i = 0; i < s.dash.size(); ++i) out_ += (i ? "," : "") + fmt("%g", s.dash[i]);
        out_ += "\"";
      }
      if (s.round && roundAttribute) out_ += std::string(" ") + roundAttribute + "=\"round\"";
    }
    out_ += "/>\n";
  }

  void text(const Shape& s) {
    out_ += "<text x=\"" + fmt("%.1f", s.points[0].x) + "\" y=\"" + fmt("%.1f", s.points[0].y) + "\" font-family=\"" + pic_.font_family +
            "\" font-size=\"" + fmt("%.1f", s.font_size) + "\" fill=\"" + hex(s.fill) + "\"" + (s.bold ? " font-weight=\"bold\"" : "") +
            (s.align == Shape::kMiddle ? " text-anchor=\"middle\"" : s.align == Shape::kEnd ? " text-anchor=\"end\"" : "");
    if (s.rotation_degrees != 0) {
      out_ += " transform=\"rotate(" + fmt("%g", s.rotation_degrees) + " " + fmt("%.1f", s.points[0].x) + " " + fmt("%.1f", s.points[0].y) + ")\"";
    }
    out_ += ">" + escapeXml(s.text) + "</text>\n";
  }

  const Picture& pic_;
  std::string out_;
  int clips_ = 0;
};

}  // namespace

std::string pictureSvg(const Picture& picture) { return SvgWriter(picture).write(); }

}  // namespace kine::render
