// `kine render` as a user runs it: a learned action.json, a BVH and a glTF as PNG and SVG,
// the SVG drawn by librsvg (an independent SVG reader) to the same picture as our PNG, and
// wrong arguments refused with exit 2 and nothing written.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <glm/common.hpp>
#include <gtest/gtest.h>

#include "tests/render/png_image.h"
#include "tests/tools/cli_run.h"

namespace {

using kine_test::runKine;
using kine_test::slurpFile;

class RenderCli : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = testing::TempDir() + "kine_render_cli_" + std::to_string(::getpid()) + "/";
    std::filesystem::create_directories(dir_);
    const kine_test::CommandResult r = runKine("learn --control fk --seed 1 --out " + dir_ + "act");
    ASSERT_EQ(r.status, 0) << r.err;
  }
  static std::string dir_;
};
std::string RenderCli::dir_;

TEST_F(RenderCli, ActionPngHasTheSizeTheFramesAndTheTouch) {
  const std::string out = dir_ + "strip.png";
  const kine_test::CommandResult r = runKine("render " + dir_ + "act/action.json -o " + out + " --frames 5 --size 1000x300");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("5 frames"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("touch at frame"), std::string::npos) << r.out;
  const kine_test::Image img = kine_test::decodePng(slurpFile(out));
  ASSERT_EQ(img.width, 1000);
  ASSERT_EQ(img.height, 300);
  // Every panel shows something other than the white background and the floor's greys: the
  // body's blue.
  for (int k = 0; k < 5; ++k) {
    int blue = 0;
    for (int y = 0; y < 270; ++y) {
      for (int x = k * 200; x < (k + 1) * 200; ++x) {
        const glm::vec3 c = img.at(x, y);
        blue += c.b > c.r + 0.15f;
      }
    }
    EXPECT_GT(blue, 500) << "panel " << k;
  }
}

TEST_F(RenderCli, SvgDrawnByLibrsvgLooksLikeOurPng) {
  const std::string svg = dir_ + "strip.svg", png = dir_ + "strip_same.png", rsvg = dir_ + "strip_rsvg.png";
  for (const std::string& out : {svg, png}) {
    const kine_test::CommandResult r = runKine("render " + dir_ + "act/action.json -o " + out + " --frames 3 --size 900x320 --view side");
    ASSERT_EQ(r.status, 0) << r.err;
  }
  const std::string svgText = slurpFile(svg);
  EXPECT_EQ(svgText.rfind("<?xml", 0), 0u);
  EXPECT_NE(svgText.find("touch</text>"), std::string::npos);
  ASSERT_EQ(std::system(("rsvg-convert -b white -o " + rsvg + " " + svg).c_str()), 0) << "rsvg-convert (librsvg2-bin) could not draw our SVG";
  const kine_test::Image a = kine_test::decodePng(slurpFile(png)), b = kine_test::decodePng(slurpFile(rsvg));
  ASSERT_EQ(a.width, b.width);
  ASSERT_EQ(a.height, b.height);
  double total = 0;
  int far = 0;
  for (int y = 0; y < a.height; ++y) {
    for (int x = 0; x < a.width; ++x) {
      const glm::vec3 d = glm::abs(a.at(x, y) - b.at(x, y));
      total += d.r + d.g + d.b;
      far += d.r + d.g + d.b > 0.3f;
    }
  }
  const double pixels = static_cast<double>(a.width) * a.height;
  // The same shapes: the pictures differ only at antialiased edges and in text hinting.
  EXPECT_LT(total / (3 * pixels), 0.01);
  EXPECT_LT(far / pixels, 0.02);  // measured: 0.5% mean difference; 1% of the pixels, at edges and in text
}

// The caption carries the input's file name, whose bytes need not be UTF-8 (a Latin-1 "é",
// an escape byte): the SVG stays well-formed XML that librsvg draws, the PNG's text is drawn.
TEST_F(RenderCli, ANameThatIsNotUtf8GivesAValidSvgAndPng) {
  const std::string input = dir_ + "caf\xe9\x1b\xed\xa0\x80.bvh";
  std::filesystem::copy_file(std::string(KINE_TEST_DATA) + "/world/bandai_like.bvh", input, std::filesystem::copy_options::overwrite_existing);
  const std::string svg = dir_ + "latin1.svg", png = dir_ + "latin1.png", rsvg = dir_ + "latin1_rsvg.png";
  for (const std::string& out : {svg, png}) {
    const kine_test::CommandResult r = runKine("render '" + input + "' -o " + out + " --frames 2 --size 600x300");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(r.out.find('\x1b'), std::string::npos) << "a raw escape byte reached the terminal";
  }
  const std::string text = slurpFile(svg);
  EXPECT_NE(text.find("caf\xef\xbf\xbd\xef\xbf\xbd\xef\xbf\xbd\xef\xbf\xbd\xef\xbf\xbd.bvh"), std::string::npos)
      << "each byte that is not UTF-8 (and the control byte) becomes U+FFFD";
  EXPECT_EQ(std::system(("rsvg-convert -b white -o " + rsvg + " " + svg).c_str()), 0) << "librsvg refused the SVG";
  EXPECT_EQ(kine_test::decodePng(slurpFile(png)).width, 600);
}

TEST_F(RenderCli, BvhAndGltfRender) {
  for (const std::string& input : {std::string(KINE_TEST_DATA) + "/world/bandai_like.bvh", std::string(KINE_TEST_DATA) + "/character/textured_character.glb"}) {
    const std::string out = dir_ + "rig.png";
    std::remove(out.c_str());
    const kine_test::CommandResult r = runKine("render " + input + " -o " + out + " --frames 4 --size 800x300");
    ASSERT_EQ(r.status, 0) << input << ": " << r.err;
    const kine_test::Image img = kine_test::decodePng(slurpFile(out));
    ASSERT_EQ(img.width, 800) << input;
    if (input.find(".glb") == std::string::npos) continue;
    // The character's own mesh, its checker texture sampled: both of its colours are drawn.
    int dark = 0, light = 0;
    for (int y = 0; y < img.height; ++y) {
      for (int x = 0; x < img.width; ++x) {
        const glm::vec3 c = img.at(x, y);
        dark += c.r > 0.3f && c.r > 2.5f * c.g && c.r > 2.5f * c.b;
        light += c.r > 0.75f && c.g > 0.6f && c.b < 0.72f && c.r - c.b > 0.15f;
      }
    }
    EXPECT_GT(dark, 200) << "no pixels of the texture's red squares";
    EXPECT_GT(light, 200) << "no pixels of the texture's light squares";
  }
}

TEST_F(RenderCli, WrongArgumentsExitTwoAndWriteNothing) {
  const std::string action = dir_ + "act/action.json", out = dir_ + "never.png";
  std::remove(out.c_str());
  const std::pair<std::string, std::string> cases[] = {
      {"render " + action + " -o " + out + " --frames 0", "--frames"},
      {"render " + action + " -o " + out + " --size 10x10", "--size"},
      {"render " + action + " -o " + out + " --size big", "--size"},
      {"render " + action + " -o " + out + " --view top", "--view"},
      {"render " + action + " -o " + dir_ + "never.jpg", ".png or .svg"},
      {"render " + dir_ + "missing.json -o " + out, "missing.json"},
      {"render " + std::string(KINE_TEST_DATA) + "/world/bandai_like.bvh -o " + out + " --units parsecs", "--units"},
      {"render " + action + " -o " + action + " --format svg", ""},
  };
  for (const auto& [args, says] : cases) {
    const kine_test::CommandResult r = runKine(args);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(says), std::string::npos) << args << "\n" << r.err;
    EXPECT_FALSE(std::filesystem::exists(out)) << args;
  }
  EXPECT_FALSE(std::filesystem::exists(dir_ + "never.jpg"));
  // The action.json asked to be its own output is untouched.
  EXPECT_NE(slurpFile(action).find("kine-action"), std::string::npos);
}

}  // namespace
