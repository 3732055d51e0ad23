// The learning curve's picture: axes, labels and legend in the SVG; the plot's scale checked
// against the numbers it must come from; the same picture as a PNG.
#include "render/curve_plot.h"

#include <algorithm>

#include <gtest/gtest.h>

#include "render/png.h"
#include "render/svg.h"
#include "tests/render/png_image.h"

namespace kine::render {
namespace {

std::vector<learn::CurvePoint> sample() {
  std::vector<learn::CurvePoint> c;
  for (int e = 1; e <= 120; ++e) c.push_back({e, e < 100 ? 2 + e / 10 : 5, 3.5 + e * 0.01, e >= 100 ? 5 : -1, e * 1e-4});
  return c;
}

int count(const std::string& s, const std::string& what) {
  int n = 0;
  for (std::size_t at = s.find(what); at != std::string::npos; at = s.find(what, at + 1)) ++n;
  return n;
}

TEST(CurvePlot, SvgHasAxesLabelsLegendAndOneLinePerSeries) {
  const std::vector<learn::CurvePoint> a = sample(), b = sample();
  const std::string svg = curveSvg({{"fk, seed 1", &a, 100, 5}, {"ik <seed 2>", &b, -1, -1}}, "Door & curves");
  EXPECT_EQ(count(svg, "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"800\" height=\"480\""), 1);
  EXPECT_EQ(count(svg, "</svg>"), 1);
  EXPECT_EQ(count(svg, "stroke-width=\"2\""), 2);  // one moving average per series
  EXPECT_NE(svg.find(">epoch (one trial"), std::string::npos);
  EXPECT_NE(svg.find("low-level actions per epoch"), std::string::npos);
  EXPECT_NE(svg.find("Door &amp; curves"), std::string::npos);  // text is escaped
  EXPECT_NE(svg.find("ik &lt;seed 2&gt;: not solved"), std::string::npos);
  EXPECT_NE(svg.find("fk, seed 1: solved at epoch 100, 5 actions"), std::string::npos);
  // Tick labels run from 0 past the last epoch.
  EXPECT_NE(svg.find(">0</text>"), std::string::npos);
  EXPECT_NE(svg.find(">120</text>"), std::string::npos);
  // Every opened element is closed or self-closing: < and > balance.
  EXPECT_EQ(count(svg, "<"), count(svg, ">"));
}

TEST(CurvePlot, PointsSitWhereTheScalesPutThem) {
  // 120 epochs: ticks every 20 (about 8 of them), so the x axis ends at 120 and epoch e is at
  // 80 + 690 e / 120 pixels. Averages up to 4.7 and raw actions up to 11: the y axis is cut at
  // max(1.6 x 4.7, 10) = 10 (ticks every 2), so value v is at 50 + 360 (1 - v / 10).
  const std::vector<learn::CurvePoint> a = sample();
  const Picture p = curvePicture({{"fk", &a, 100, 5}}, "t");
  EXPECT_EQ(p.width, 800);
  EXPECT_EQ(p.height, 480);
  const Shape* average = nullptr;
  std::vector<const Shape*> dots;
  for (const Shape& s : p.shapes) {
    if (s.kind == Shape::kPolyline && s.stroke_width == 2) average = &s;
    if (s.kind == Shape::kCircle) dots.push_back(&s);
  }
  ASSERT_NE(average, nullptr);
  ASSERT_EQ(dots.size(), a.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_NEAR(dots[i]->points[0].x, 80 + 690.0 * a[i].epoch / 120, 1e-9);
    EXPECT_NEAR(dots[i]->points[0].y, 50 + 360.0 * (1 - std::min(a[i].actions, 10) / 10.0), 1e-9);  // 11 is cut at the top
    EXPECT_NEAR(average->points[i].y, 50 + 360.0 * (1 - a[i].average / 10.0), 1e-9);
  }
  // The solved epoch's dashed line stands at epoch 100.
  bool dashed = false;
  for (const Shape& s : p.shapes) {
    if (s.kind == Shape::kPolyline && s.dash.size() == 2 && s.dash[0] == 6) {
      dashed = true;
      EXPECT_NEAR(s.points[0].x, 80 + 690.0 * 100 / 120, 1e-9);
    }
  }
  EXPECT_TRUE(dashed);
}

TEST(CurvePlot, TheSamePictureIsAPng) {
  const std::vector<learn::CurvePoint> a = sample();
  const kine_test::Image img = kine_test::decodePng(picturePng(curvePicture({{"fk", &a, 100, 5}}, "t")));
  EXPECT_EQ(img.width, 800);
  EXPECT_EQ(img.height, 480);
  // White outside the plot, the black frame at its top left corner (80, 50).
  EXPECT_GT(img.at(5, 5).g, 0.99f);
  EXPECT_LT(img.at(80, 200).g, 0.7f);
}

}  // namespace
}  // namespace kine::render
