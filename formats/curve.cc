#include "formats/curve.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "formats/detail/xml_text.h"

namespace kine::formats {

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

using detail::escapeXml;
}  // namespace

std::string curveCsv(const std::vector<learn::CurvePoint>& curve) {
  std::string out = "epoch,actions,average_actions,greedy_length,elapsed_seconds\n";
  char buf[160];
  for (const learn::CurvePoint& p : curve) {
    std::snprintf(buf, sizeof buf, "%d,%d,%.4f,", p.epoch, p.actions, p.average);
    out += buf;
    if (p.greedy_length >= 0) out += std::to_string(p.greedy_length);
    std::snprintf(buf, sizeof buf, ",%.6f\n", p.elapsed_seconds);
    out += buf;
  }
  return out;
}

std::string curveSvg(const std::vector<CurveSeries>& series, const std::string& title) {
  const double W = 800, H = 480, left = 80, right = 30, top = 50, bottom = 70;
  const double pw = W - left - right, ph = H - top - bottom;
  int maxEpoch = 1;
  double maxY = 1;
  for (const CurveSeries& s : series) {
    for (const learn::CurvePoint& p : *s.curve) {
      maxEpoch = std::max(maxEpoch, p.epoch);
      maxY = std::max(maxY, std::max(p.average, static_cast<double>(p.actions)));
    }
  }
  // The raw actions can spike to the step cap; scale to the averages when they are far lower.
  double maxAverage = 1;
  for (const CurveSeries& s : series)
    for (const learn::CurvePoint& p : *s.curve) maxAverage = std::max(maxAverage, p.average);
  const double yTop = std::min(maxY, std::max(maxAverage * 1.6, 10.0));
  const double xStep = niceStep(maxEpoch, 8), yStep = niceStep(yTop, 6);
  const double xMax = std::ceil(maxEpoch / xStep) * xStep, yMax = std::ceil(yTop / yStep) * yStep;
  auto X = [&](double e) { return left + pw * e / xMax; };
  auto Y = [&](double v) { return top + ph * (1.0 - std::min(v, yMax) / yMax); };
  const char* colours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"};

  std::string svg;
  svg += "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + fmt("%.0f", W) + "\" height=\"" + fmt("%.0f", H) +
         "\" viewBox=\"0 0 " + fmt("%.0f", W) + " " + fmt("%.0f", H) + "\" font-family=\"sans-serif\" font-size=\"13\">\n";
  svg += "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  svg += "<text x=\"" + fmt("%.1f", W / 2) + "\" y=\"28\" text-anchor=\"middle\" font-size=\"16\">" + escapeXml(title) + "</text>\n";
  // Grid and ticks.
  for (double x = 0; x <= xMax + 1e-9; x += xStep) {
    svg += "<line x1=\"" + fmt("%.1f", X(x)) + "\" y1=\"" + fmt("%.1f", top) + "\" x2=\"" + fmt("%.1f", X(x)) + "\" y2=\"" +
           fmt("%.1f", top + ph) + "\" stroke=\"#e5e5e5\"/>\n";
    svg += "<text x=\"" + fmt("%.1f", X(x)) + "\" y=\"" + fmt("%.1f", top + ph + 18) + "\" text-anchor=\"middle\">" +
           fmt("%.0f", x) + "</text>\n";
  }
  for (double y = 0; y <= yMax + 1e-9; y += yStep) {
    svg += "<line x1=\"" + fmt("%.1f", left) + "\" y1=\"" + fmt("%.1f", Y(y)) + "\" x2=\"" + fmt("%.1f", left + pw) + "\" y2=\"" +
           fmt("%.1f", Y(y)) + "\" stroke=\"#e5e5e5\"/>\n";
    svg += "<text x=\"" + fmt("%.1f", left - 8) + "\" y=\"" + fmt("%.1f", Y(y) + 4) + "\" text-anchor=\"end\">" +
           fmt(yStep < 1 ? "%.1f" : "%.0f", y) + "</text>\n";
  }
  svg += "<rect x=\"" + fmt("%.1f", left) + "\" y=\"" + fmt("%.1f", top) + "\" width=\"" + fmt("%.1f", pw) + "\" height=\"" +
         fmt("%.1f", ph) + "\" fill=\"none\" stroke=\"black\"/>\n";
  svg += "<text x=\"" + fmt("%.1f", left + pw / 2) + "\" y=\"" + fmt("%.1f", H - 22) +
         "\" text-anchor=\"middle\">epoch (one trial from the start to a terminal state)</text>\n";
  svg += "<text transform=\"translate(22," + fmt("%.1f", top + ph / 2) +
         ") rotate(-90)\" text-anchor=\"middle\">low-level actions per epoch</text>\n";
  svg += "<text x=\"" + fmt("%.1f", left) + "\" y=\"" + fmt("%.1f", H - 6) +
         "\" font-size=\"11\" fill=\"#555\">thick line: moving average; dots: each epoch; thin line: greedy solution length; "
         "dashed: epoch solved</text>\n";

  for (std::size_t k = 0; k < series.size(); ++k) {
    const CurveSeries& s = series[k];
    const std::string c = colours[k % 6];
    if (k == 0) {
      svg += "<rect x=\"" + fmt("%.1f", left + pw - 338) + "\" y=\"" + fmt("%.1f", top + 4) + "\" width=\"334\" height=\"" +
             fmt("%.0f", 20.0 * static_cast<double>(series.size()) + 6) + "\" fill=\"white\" fill-opacity=\"0.85\"/>\n";
    }
    // Raw actions, thinned to at most ~1500 dots.
    const std::size_t n = s.curve->size();
    const std::size_t every = std::max<std::size_t>(1, n / 1500);
    svg += "<g fill=\"" + c + "\" fill-opacity=\"0.18\">";
    for (std::size_t i = 0; i < n; i += every) {
      const learn::CurvePoint& p = (*s.curve)[i];
      svg += "<circle cx=\"" + fmt("%.1f", X(p.epoch)) + "\" cy=\"" + fmt("%.1f", Y(p.actions)) + "\" r=\"1.5\"/>";
    }
    svg += "</g>\n<polyline fill=\"none\" stroke=\"" + c + "\" stroke-width=\"2\" points=\"";
    const std::size_t lineEvery = std::max<std::size_t>(1, n / 2000);
    for (std::size_t i = 0; i < n; i += lineEvery) {
      const learn::CurvePoint& p = (*s.curve)[i];
      svg += fmt("%.1f", X(p.epoch)) + "," + fmt("%.1f", Y(p.average)) + " ";
    }
    if (n > 0) svg += fmt("%.1f", X(s.curve->back().epoch)) + "," + fmt("%.1f", Y(s.curve->back().average));
    svg += "\"/>\n";
    // The greedy solution length after each epoch, where the greedy policy reaches the goal.
    svg += "<path fill=\"none\" stroke=\"" + c + "\" stroke-width=\"1\" stroke-opacity=\"0.7\" d=\"";
    bool pen = false;
    for (std::size_t i = 0; i < n; ++i) {
      const learn::CurvePoint& p = (*s.curve)[i];
      if (p.greedy_length < 0) {
        pen = false;
        continue;
      }
      svg += (pen ? "L" : "M") + fmt("%.1f", X(p.epoch)) + "," + fmt("%.1f", Y(p.greedy_length)) + " ";
      pen = true;
    }
    svg += "\"/>\n";
    if (s.epochs_to_solution > 0) {
      svg += "<line x1=\"" + fmt("%.1f", X(s.epochs_to_solution)) + "\" y1=\"" + fmt("%.1f", top) + "\" x2=\"" +
             fmt("%.1f", X(s.epochs_to_solution)) + "\" y2=\"" + fmt("%.1f", top + ph) + "\" stroke=\"" + c +
             "\" stroke-dasharray=\"6,4\"/>\n";
    }
    if (s.solution_length > 0) {
      svg += "<line x1=\"" + fmt("%.1f", left) + "\" y1=\"" + fmt("%.1f", Y(s.solution_length)) + "\" x2=\"" +
             fmt("%.1f", left + pw) + "\" y2=\"" + fmt("%.1f", Y(s.solution_length)) + "\" stroke=\"" + c +
             "\" stroke-dasharray=\"2,3\"/>\n";
    }
    // Legend.
    const double ly = top + 18 + 20 * static_cast<double>(k);
    std::string label = s.label;
    if (s.solution_length > 0) {
      label += ": solved at epoch " + std::to_string(s.epochs_to_solution) + ", " + std::to_string(s.solution_length) + " actions";
    } else {
      label += ": not solved";
    }
    svg += "<rect x=\"" + fmt("%.1f", left + pw - 330) + "\" y=\"" + fmt("%.1f", ly - 10) + "\" width=\"14\" height=\"4\" fill=\"" +
           c + "\"/>\n";
    svg += "<text x=\"" + fmt("%.1f", left + pw - 310) + "\" y=\"" + fmt("%.1f", ly - 4) + "\">" + escapeXml(label) + "</text>\n";
  }
  svg += "</svg>\n";
  return svg;
}

}  // namespace kine::formats
