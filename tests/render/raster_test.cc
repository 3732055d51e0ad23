// The raster against hand-worked values: sRGB, Lambert light, where a corner lands in pixels,
// painter's order, and see-through scenery.
#include "render/raster.h"

#include <cmath>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

namespace kine::render {
namespace {

// Looking down -Z from (0, 0, 5); the image plane mapped 100 pixels a unit about (200, 150).
PanelView frontView() {
  PanelView v;
  v.camera.eye = {0, 0, 5};
  v.camera.focal = 2.0f;
  v.near = 0.1f;
  v.centre = {200, 150};
  v.scale = 100;
  return v;
}

TEST(Raster, SrgbMatchesTheStandardCurve) {
  EXPECT_FLOAT_EQ(srgb(0.0f), 0.0f);
  EXPECT_NEAR(srgb(1.0f), 1.0f, 1e-6f);
  EXPECT_NEAR(srgb(0.002f), 12.92f * 0.002f, 1e-7f);
  EXPECT_NEAR(srgb(0.5f), 1.055 * std::pow(0.5, 1 / 2.4) - 0.055, 1e-5);  // 0.7354
  EXPECT_FLOAT_EQ(srgb(2.0f), srgb(1.0f));  // clamped
}

TEST(Raster, ATriangleFacingTheLightIsLitFullyAndLandsWhereItProjects) {
  const PanelView v = frontView();
  // In the plane z = 0, facing the camera; the light straight at it: 0.32 + 0.68 x 1 = 1.
  const Triangle t{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {0.5f, 0.25f, 0.1f}, Role::kBody, -1};
  PanelRaster raster;
  raster.resetBounds();
  std::vector<Shape> out;
  raster.triangles(v, {t}, {0, 0, 1}, 10.0f, 0, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_NEAR(out[0].fill.r, srgb(0.5f), 1e-6f);
  EXPECT_NEAR(out[0].fill.g, srgb(0.25f), 1e-6f);
  EXPECT_EQ(out[0].opacity, 1.0f);
  // (1, 0, 0) at depth 5 projects to x = 2 x 1 / 5 = 0.4: pixel 200 + 40; (0, 1, 0) to y = -0.4: pixel 150 - 40.
  ASSERT_EQ(out[0].points.size(), 3u);
  EXPECT_NEAR(out[0].points[0].x, 200, 1e-4);
  EXPECT_NEAR(out[0].points[1].x, 240, 1e-4);
  EXPECT_NEAR(out[0].points[2].y, 110, 1e-4);
  EXPECT_NEAR(raster.body_max.x, 240, 1e-4);
  // Lit from 60 degrees off its normal: 0.32 + 0.68 cos 60 = 0.66.
  out.clear();
  raster.triangles(v, {t}, {std::sin(1.0472f), 0, std::cos(1.0472f)}, 10.0f, 0, out);
  EXPECT_NEAR(out[0].fill.r, srgb(0.5f * 0.66f), 1e-4f);
}

TEST(Raster, FarTrianglesAreDrawnFirstAndSceneryInFrontOfTheBodyIsSeeThrough) {
  const PanelView v = frontView();
  const Triangle body{{{-0.5f, -0.5f, 0}, {0.5f, -0.5f, 0}, {0, 0.5f, 0}}, {0, 0, 1}, Role::kBody, -1};
  const Triangle wall{{{-2, -2, 1}, {2, -2, 1}, {0, 2, 1}}, {1, 0, 0}, Role::kScenery, 0};
  const Triangle back{{{-2, -2, -1}, {2, -2, -1}, {0, 2, -1}}, {0, 1, 0}, Role::kScenery, 1};
  PanelRaster raster;
  raster.resetBounds();
  std::vector<Shape> out;
  raster.triangles(v, {wall, body, back}, {0, 0, 1}, 100.0f, 2, out);
  ASSERT_EQ(out.size(), 3u);
  // Far to near: the back (green), the body (blue), the wall in front (red), see-through.
  EXPECT_GT(out[0].fill.g, 0.5f);
  EXPECT_GT(out[1].fill.b, 0.5f);
  EXPECT_GT(out[2].fill.r, 0.5f);
  EXPECT_EQ(out[0].opacity, 1.0f);
  EXPECT_EQ(out[1].opacity, 1.0f);
  EXPECT_EQ(out[2].opacity, kSeeThrough);
}

}  // namespace
}  // namespace kine::render
