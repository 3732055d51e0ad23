#include "render/curve_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "render/svg.h"

namespace kine::render {

namespace {

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

// A "nice" tick step (1, 2 or 5 times a power of ten) giving about `target` ticks.
double niceStep(double range, int target) {
  const double raw = range / std::max(1, target);
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double m : {1.0, 2.0, 5.0, 10.0}) {
    if (raw <= m * p) return m * p;
  }
  return 10.0 * p;
}

glm::vec3 rgb(unsigned hex) { return glm::vec3((hex >> 16) & 0xff, (hex >> 8) & 0xff, hex & 0xff) / 255.0f; }
const glm::vec3 kBlack(0.0f), kWhite(1.0f), kGrid = rgb(0xe5e5e5), kNote = rgb(0x555555);
const unsigned kSeriesColours[] = {0x1f77b4, 0xd62728, 0x2ca02c, 0x9467bd, 0xff7f0e, 0x8c564b};
constexpr float kFontSize = 13.0f;

// The plot's frame in pixels and its scales.
struct Plot {
  double W = 800, H = 480, left = 80, right = 30, top = 50, bottom = 70;
  double pw = W - left - right, ph = H - top - bottom;
  double xMax = 1, yMax = 1, xStep = 1, yStep = 1;
  double X(double e) const { return left + pw * e / xMax; }
  double Y(double v) const { return top + ph * (1.0 - std::min(v, yMax) / yMax); }
};

Shape text(double x, double y, std::string s, Shape::Align align = Shape::kStart, float size = kFontSize, glm::vec3 colour = kBlack) {
  Shape t;
  t.kind = Shape::kText;
  t.points = {{x, y}};
  t.text = std::move(s);
  t.align = align;
  t.font_size = size;
  t.fill = colour;
  return t;
}

Shape line(std::vector<glm::dvec2> points, const glm::vec3& colour, float width = 1.0f, std::vector<float> dash = {}) {
  Shape l;
  l.kind = Shape::kPolyline;
  l.points = std::move(points);
  l.stroke = colour;
  l.stroke_width = width;
  l.round = false;
  l.dash = std::move(dash);
  return l;
}

Shape rect(double x, double y, double w, double h, const glm::vec3& fill, float opacity = 1.0f) {
  Shape r;
  r.kind = Shape::kPolygon;
  r.points = {{x, y}, {x + w, y}, {x + w, y + h}, {x, y + h}};
  r.fill = fill;
  r.opacity = opacity;
  return r;
}

Plot scalePlot(const std::vector<CurveSeries>& series) {
  Plot p;
  int maxEpoch = 1;
  double maxY = 1;
  for (const CurveSeries& s : series) {
    for (const learn::CurvePoint& c : *s.curve) {
      maxEpoch = std::max(maxEpoch, c.epoch);
      maxY = std::max(maxY, std::max(c.average, static_cast<double>(c.actions)));
    }
  }
  // The raw actions can spike to the step cap; scale to the averages when they are far lower.
  double maxAverage = 1;
  for (const CurveSeries& s : series)
    for (const learn::CurvePoint& c : *s.curve) maxAverage = std::max(maxAverage, c.average);
  const double yTop = std::min(maxY, std::max(maxAverage * 1.6, 10.0));
  p.xStep = niceStep(maxEpoch, 8), p.yStep = niceStep(yTop, 6);
  p.xMax = std::ceil(maxEpoch / p.xStep) * p.xStep, p.yMax = std::ceil(yTop / p.yStep) * p.yStep;
  return p;
}

// Title, grid, ticks, the frame and the axis labels.
void drawAxes(const Plot& p, const std::string& title, std::vector<Shape>& out) {
  out.push_back(text(p.W / 2, 28, title, Shape::kMiddle, 16));
  for (double x = 0; x <= p.xMax + 1e-9; x += p.xStep) {
    out.push_back(line({{p.X(x), p.top}, {p.X(x), p.top + p.ph}}, kGrid));
    out.push_back(text(p.X(x), p.top + p.ph + 18, fmt("%.0f", x), Shape::kMiddle));
  }
  for (double y = 0; y <= p.yMax + 1e-9; y += p.yStep) {
    out.push_back(line({{p.left, p.Y(y)}, {p.left + p.pw, p.Y(y)}}, kGrid));
    out.push_back(text(p.left - 8, p.Y(y) + 4, fmt(p.yStep < 1 ? "%.1f" : "%.0f", y), Shape::kEnd));
  }
  Shape frame = rect(p.left, p.top, p.pw, p.ph, kWhite);
  frame.filled = false;
  frame.stroke = kBlack;
  frame.stroke_width = 1;
  frame.round = false;
  out.push_back(frame);
  out.push_back(text(p.left + p.pw / 2, p.H - 22, "epoch (one trial from the start to a terminal state)", Shape::kMiddle));
  Shape yLabel = text(22, p.top + p.ph / 2, "low-level actions per epoch", Shape::kMiddle);
  yLabel.rotation_degrees = -90;
  out.push_back(yLabel);
  out.push_back(text(p.left, p.H - 6,
                     "thick line: moving average; dots: each epoch; thin line: greedy solution length; dashed: epoch solved",
                     Shape::kStart, 11, kNote));
}

// One series: its dots, its average, its greedy length, its marks and its legend entry (k-th).
void drawSeries(const Plot& p, const CurveSeries& s, std::size_t k, const glm::vec3& c, std::vector<Shape>& out) {
  // Raw actions, thinned to at most ~1500 dots.
  const std::size_t n = s.curve->size();
  const std::size_t every = std::max<std::size_t>(1, n / 1500);
  for (std::size_t i = 0; i < n; i += every) {
    const learn::CurvePoint& e = (*s.curve)[i];
    Shape dot;
    dot.kind = Shape::kCircle;
    dot.points = {{p.X(e.epoch), p.Y(e.actions)}};
    dot.radius = 1.5f;
    dot.fill = c;
    dot.opacity = 0.18f;
    out.push_back(dot);
  }
  if (n > 0) {
    std::vector<glm::dvec2> average;
    const std::size_t lineEvery = std::max<std::size_t>(1, n / 2000);
    for (std::size_t i = 0; i < n; i += lineEvery) average.push_back({p.X((*s.curve)[i].epoch), p.Y((*s.curve)[i].average)});
    average.push_back({p.X(s.curve->back().epoch), p.Y(s.curve->back().average)});
    out.push_back(line(std::move(average), c, 2));
  }
  // The greedy solution length after each epoch, where the greedy policy reaches the goal: a
  // line through each run of such epochs.
  std::vector<glm::dvec2> run;
  auto endRun = [&] {
    if (run.size() >= 2) {
      Shape greedy = line(run, c);
      greedy.opacity = 0.7f;
      out.push_back(greedy);
    }
    run.clear();
  };
  for (const learn::CurvePoint& e : *s.curve) {
    if (e.greedy_length < 0) endRun();
    else run.push_back({p.X(e.epoch), p.Y(e.greedy_length)});
  }
  endRun();
  if (s.epochs_to_solution > 0) out.push_back(line({{p.X(s.epochs_to_solution), p.top}, {p.X(s.epochs_to_solution), p.top + p.ph}}, c, 1, {6, 4}));
  if (s.solution_length > 0) out.push_back(line({{p.left, p.Y(s.solution_length)}, {p.left + p.pw, p.Y(s.solution_length)}}, c, 1, {2, 3}));
  // Legend.
  const double ly = p.top + 18 + 20 * static_cast<double>(k);
  std::string label = s.label;
  if (s.solution_length > 0) {
    label += ": solved at epoch " + std::to_string(s.epochs_to_solution) + ", " + std::to_string(s.solution_length) + " actions";
  } else {
    label += ": not solved";
  }
  out.push_back(rect(p.left + p.pw - 330, ly - 10, 14, 4, c));
  out.push_back(text(p.left + p.pw - 310, ly - 4, label));
}

}  // namespace

Picture curvePicture(const std::vector<CurveSeries>& series, const std::string& title) {
  const Plot p = scalePlot(series);
  Picture pic;
  pic.width = static_cast<int>(p.W);
  pic.height = static_cast<int>(p.H);
  pic.background = kWhite;
  pic.font_family = "sans-serif";
  drawAxes(p, title, pic.shapes);
  for (std::size_t k = 0; k < series.size(); ++k) {
    if (k == 0) pic.shapes.push_back(rect(p.left + p.pw - 338, p.top + 4, 334, 20.0 * static_cast<double>(series.size()) + 6, kWhite, 0.85f));
    drawSeries(p, series[k], k, rgb(kSeriesColours[k % 6]), pic.shapes);
  }
  return pic;
}

std::string curveSvg(const std::vector<CurveSeries>& series, const std::string& title) { return pictureSvg(curvePicture(series, title)); }

}  // namespace kine::render
