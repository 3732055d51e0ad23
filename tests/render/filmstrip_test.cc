// The filmstrip: frame choice, camera fitting, depth order, see-through scenery, and the PNG
// as cairo decodes it back.
#include "render/filmstrip.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <stdexcept>
#include <string>

#include <glm/geometric.hpp>
#include <glm/common.hpp>
#include <gtest/gtest.h>

#include "render/png.h"
#include "render/scene_triangles.h"
#include "render/svg.h"
#include "tests/render/png_image.h"

namespace kine::render {
namespace {

const glm::vec3 kAxes[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};

std::vector<Triangle> box(glm::vec3 centre, glm::vec3 half, glm::vec3 colour, Role role = Role::kBody, int object = -1) {
  std::vector<Triangle> out;
  appendBoxTriangles(centre, kAxes, half, colour, role, out, object);
  return out;
}

// Which of the colours is nearest the pixel: red wins when the pixel is mostly red, and so on.
char dominant(const glm::vec3& c) {
  if (c.r > 1.5f * c.g && c.r > 1.5f * c.b) return 'r';
  if (c.g > 1.5f * c.r && c.g > 1.5f * c.b) return 'g';
  if (c.b > 1.5f * c.r && c.b > 1.5f * c.g) return 'b';
  return '?';
}

TEST(Filmstrip, ChooseFramesSpreadsKeepsKeyFramesAndIsSorted) {
  EXPECT_EQ(chooseFrames(105, 6), (std::vector<int>{0, 21, 42, 62, 83, 104}));
  EXPECT_EQ(chooseFrames(105, 6, {33}), (std::vector<int>{0, 21, 33, 62, 83, 104}));
  EXPECT_EQ(chooseFrames(3, 10), (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(chooseFrames(50, 1), (std::vector<int>{0}));
  EXPECT_TRUE(chooseFrames(0, 4).empty());
  // Two key frames near the same chosen one: both kept, neither displaces the other.
  const std::vector<int> both = chooseFrames(100, 4, {48, 52});
  EXPECT_EQ(both, (std::vector<int>{0, 48, 52, 99}));
  // No room: the first and last stay.
  EXPECT_EQ(chooseFrames(100, 2, {48}), (std::vector<int>{0, 99}));
  EXPECT_NE(std::find(both.begin(), both.end(), 48), both.end());
  EXPECT_NE(std::find(both.begin(), both.end(), 52), both.end());
  EXPECT_TRUE(std::is_sorted(both.begin(), both.end()));
}

TEST(Filmstrip, EveryPanelShowsTheWholeBodyWhereverItIs) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-3.0f, 3.0f);
  for (View view : {View::kFront, View::kSide, View::kThreeQuarter}) {
    std::vector<Frame> frames;
    for (int k = 0; k < 5; ++k) {
      Frame f;
      f.frame = k;
      const glm::vec3 at(u(rng), 0.9f, u(rng));
      f.triangles = box(at, {0.2f, 0.9f, 0.15f}, {0.3f, 0.4f, 0.8f});
      const auto arm = box(at + glm::vec3(0.5f, 0.5f, 0.3f), {0.4f, 0.05f, 0.05f}, {0.9f, 0.5f, 0.2f});
      f.triangles.insert(f.triangles.end(), arm.begin(), arm.end());
      frames.push_back(f);
    }
    FilmstripOptions o;
    o.view = view;
    o.width = 1000;
    o.height = 300;
    const Filmstrip p = renderFilmstrip(frames, o);
    ASSERT_EQ(p.panels.size(), 5u);
    for (const Filmstrip::Panel& panel : p.panels) {
      // Inside the panel's picture area (above the caption band), not cut off at any side.
      EXPECT_GE(panel.image_min.x, panel.origin.x);
      EXPECT_GE(panel.image_min.y, panel.origin.y);
      EXPECT_LE(panel.image_max.x, panel.origin.x + panel.size.x);
      EXPECT_LE(panel.image_max.y, panel.origin.y + panel.size.y * 0.91f);
      // And not lost in it: at least a third of the height.
      EXPECT_GT(panel.image_max.y - panel.image_min.y, 0.33f * panel.size.y);
    }
  }
}

TEST(Filmstrip, TheNearerBoxHidesTheFartherInEitherOrder) {
  // Seen from the front (the character faces +Z, the camera is on +Z): the red box is nearer.
  const auto red = box({0, 1, 0.6f}, {0.3f, 0.3f, 0.1f}, {0.9f, 0.05f, 0.05f});
  const auto blue = box({0, 1, -0.6f}, {0.6f, 0.6f, 0.1f}, {0.05f, 0.05f, 0.9f});
  for (bool redFirst : {true, false}) {
    Frame f;
    f.triangles = redFirst ? red : blue;
    const auto& second = redFirst ? blue : red;
    f.triangles.insert(f.triangles.end(), second.begin(), second.end());
    FilmstripOptions o;
    o.view = View::kFront;
    o.width = 400;
    o.height = 440;
    const Filmstrip p = renderFilmstrip({f}, o);
    const kine_test::Image img = kine_test::decodePng(picturePng(p.picture));
    ASSERT_EQ(img.width, 400);
    ASSERT_EQ(img.height, 440);
    // The centre of the scene is the red box's; a point inside the blue box's border but
    // outside the red one shows blue.
    const glm::vec2 c = 0.5f * (p.panels[0].image_min + p.panels[0].image_max);
    EXPECT_EQ(dominant(img.at(static_cast<int>(c.x), static_cast<int>(c.y))), 'r') << "red first: " << redFirst;
    const float w = p.panels[0].image_max.x - p.panels[0].image_min.x;
    EXPECT_EQ(dominant(img.at(static_cast<int>(p.panels[0].image_min.x + 0.12f * w), static_cast<int>(c.y))), 'b') << "red first: " << redFirst;
  }
}

TEST(Filmstrip, SceneryBetweenTheCameraAndTheBodyIsSeeThroughAndBehindItIsNot) {
  Frame f;
  f.triangles = box({0, 0.9f, 0}, {0.2f, 0.9f, 0.15f}, {0.3f, 0.4f, 0.8f});
  const auto wall = box({0, 1.2f, 1.0f}, {2.0f, 1.2f, 0.07f}, {0.8f, 0.8f, 0.7f}, Role::kScenery, 1);
  f.triangles.insert(f.triangles.end(), wall.begin(), wall.end());
  auto wallOpacities = [&](View view) {
    FilmstripOptions o;
    o.view = view;
    const Filmstrip p = renderFilmstrip({f}, o);
    // The wall's colour, lit, is a grey-beige: the polygons whose fill is not the body's blue
    // and not the floor's.
    std::vector<float> seen;
    for (const Shape& s : p.picture.shapes) {
      if (s.kind == Shape::kPolygon && s.fill.r > 0.5f && std::fabs(s.fill.r - s.fill.b) > 0.02f && s.fill.r > s.fill.b) seen.push_back(s.opacity);
    }
    return seen;
  };
  // From the front, the wall (at z = 1) stands between the camera and the body: see-through.
  const std::vector<float> front = wallOpacities(View::kFront);
  ASSERT_FALSE(front.empty());
  for (float a : front) EXPECT_LT(a, 0.5f);
  // From behind (three-quarter), it is beyond the body: solid.
  const std::vector<float> behind = wallOpacities(View::kThreeQuarter);
  ASSERT_FALSE(behind.empty());
  for (float a : behind) EXPECT_EQ(a, 1.0f);
}

TEST(Filmstrip, PngAndSvgHaveTheAskedSizeAndCaptions) {
  Frame a, b;
  a.triangles = box({0, 0.9f, 0}, {0.2f, 0.9f, 0.15f}, {0.3f, 0.4f, 0.8f});
  b = a;
  a.frame = 0;
  b.frame = 33;
  b.time_s = 1.1;
  b.note = "touch";
  b.highlight = true;
  b.marks.push_back({{}, glm::vec3(0.3f, 1.0f, 0.4f), "touch", {0.85f, 0.15f, 0.1f}});
  FilmstripOptions o;
  o.width = 640;
  o.height = 240;
  o.title = "a <title> & more";
  const Filmstrip p = renderFilmstrip({a, b}, o);
  const kine_test::Image img = kine_test::decodePng(picturePng(p.picture));
  EXPECT_EQ(img.width, 640);
  EXPECT_EQ(img.height, 240);
  const std::string svg = pictureSvg(p.picture);
  EXPECT_NE(svg.find("width=\"640\" height=\"240\""), std::string::npos);
  EXPECT_NE(svg.find(">frame 33  1.10 s  touch</text>"), std::string::npos);
  EXPECT_NE(svg.find(">frame 0  0.00 s</text>"), std::string::npos);
  EXPECT_NE(svg.find("a &lt;title&gt; &amp; more"), std::string::npos);
  EXPECT_NE(svg.find("<circle"), std::string::npos);
  // The highlighted caption band is a warm colour in the PNG, the other a light grey.
  const glm::vec3 warm = img.at(325, 236), grey = img.at(5, 236);
  EXPECT_GT(warm.r - warm.b, 0.1f);
  EXPECT_LT(std::fabs(grey.r - grey.b), 0.02f);
}

TEST(Filmstrip, BadInputIsRefused) {
  FilmstripOptions o;
  EXPECT_THROW(renderFilmstrip({}, o), std::invalid_argument);
  Frame f;
  f.triangles = box({0, 1, 0}, {0.1f, 0.1f, 0.1f}, {1, 1, 1});
  f.triangles[3].p[1].x = std::nanf("");
  EXPECT_THROW(renderFilmstrip({f}, o), std::invalid_argument);
  o.width = 10;
  EXPECT_THROW(validate(o), std::invalid_argument);
  o.width = 800;
  o.heading = {0, 1, 0};
  EXPECT_THROW(validate(o), std::invalid_argument);
  EXPECT_THROW(parseView("top"), std::invalid_argument);
  EXPECT_EQ(parseView("side"), View::kSide);
}

}  // namespace
}  // namespace kine::render
