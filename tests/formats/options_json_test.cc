#include "formats/options_json.h"

#include <fstream>

#include <gtest/gtest.h>

namespace kine::formats {
namespace {

std::string write(const std::string& name, const std::string& text) {
  const std::string path = testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

std::string error(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(OptionsJson, ReadsABipedAndASceneFile) {
  const BipedOptions b = readBipedJson(write("c.json", R"({"type": "biped", "height": 1.6, "spine_links": 3, "root_name": "Bip001"})"));
  EXPECT_FLOAT_EQ(b.height, 1.6f);
  EXPECT_EQ(b.spine_links, 3);
  EXPECT_EQ(b.root_name, "Bip001");
  EXPECT_EQ(b.fingers, BipedOptions{}.fingers);
  const DoorSceneOptions s = readSceneJson(write("s.json", R"({"wall_distance": 0.5, "knob_height": 0.95})"));
  EXPECT_FLOAT_EQ(s.wall_distance, 0.5f);
  EXPECT_FLOAT_EQ(s.knob_height, 0.95f);
}

TEST(OptionsJson, ErrorsNameFileLineColumnExpectedAndFound) {
  const std::string p1 = write("e1.json", "{\n  \"height\": 1.6,\n  \"fingrs\": 2\n}");
  EXPECT_EQ(error([&] { readBipedJson(p1); }),
            p1 + ":3:3: expected one of finger_links, fingers, height, neck_links, proportions, root_name, spine_links, toe_links, toes, "
                 "type, found 'fingrs'");
  const std::string p2 = write("e2.json", "{\n  \"height\": \"tall\"\n}");
  EXPECT_EQ(error([&] { readBipedJson(p2); }), p2 + ":2:3: expected a number, found string");
  const std::string p3 = write("e3.json", "{\n  \"height\": 1.6,\n  \"fingers\": }");
  EXPECT_EQ(error([&] { readBipedJson(p3); }).rfind(p3 + ":3:14: expected valid JSON", 0), 0u) << error([&] { readBipedJson(p3); });
  const std::string p4 = write("e4.json", R"({"height": 9})");
  EXPECT_NE(error([&] { readBipedJson(p4); }).find("height: expected metres in (0, 3]"), std::string::npos);
  EXPECT_NE(error([&] { readSceneJson(write("e5.json", R"({"knob_inset": 2})")); }).find("knob_inset"), std::string::npos);
  EXPECT_NE(error([&] { readBipedJson("/nonexistent/c.json"); }).find("cannot open"), std::string::npos);
}

}  // namespace
}  // namespace kine::formats
