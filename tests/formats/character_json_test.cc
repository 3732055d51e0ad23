// The character file's reader (formats/character_json.h): a Biped's fields, and every
// malformed file named at its line and column.
#include "formats/character_json.h"

#include <gtest/gtest.h>

#include "tests/formats/json_file_cases.h"

namespace kine::formats {
namespace {

using test::BadFile;
using test::error;
using test::expectErrors;
using test::write;

TEST(CharacterJson, ReadsABipedFile) {
  const BipedOptions b = readBipedJson(write("c.json", R"({"type": "biped", "height": 1.6, "spine_links": 3, "root_name": "Bip001"})"));
  EXPECT_FLOAT_EQ(b.height, 1.6f);
  EXPECT_EQ(b.spine_links, 3);
  EXPECT_EQ(b.root_name, "Bip001");
  EXPECT_EQ(b.fingers, BipedOptions{}.fingers);
  // The ends of the documented height range are accepted.
  EXPECT_FLOAT_EQ(readBipedJson(write("short.json", R"({"height": 0.5})")).height, 0.5f);
  EXPECT_FLOAT_EQ(readBipedJson(write("tall.json", R"({"height": 3})")).height, 3.0f);
}

TEST(CharacterJson, MalformedBipedFiles) {
  const std::string heights = "a number of metres from 0.5 to 3 for \"height\", found ";
  const BadFile cases[] = {
      {"unknown field", "{\n  \"height\": 1.6,\n  @\"fingrs\": 2\n}",
       "expected one of finger_links, fingers, height, neck_links, proportions, root_name, spine_links, toe_links, toes, type, "
       "found \"fingrs\""},
      {"height is text", "{\n  \"height\": @\"tall\"\n}", "expected " + heights + "\"tall\""},
      {"height too small", "{\"height\": @1e-30}", "expected " + heights + "1e-30"},
      {"height too large", "{\"height\": @9}", "expected " + heights + "9"},
      {"height negative", "{\"height\": @-1.75}", "expected " + heights + "-1.75"},
      {"height overflows a double", "{\"height\": @1e400}", "expected a number a double can hold, found 1e400"},
      {"height duplicated", "{\"height\": 1.6, @\"height\": null}", "expected each key once in an object, found \"height\" again (first at 1:2)"},
      {"spine links past an int", "{\"spine_links\": @4294967298}",
       "expected a whole number from -2147483648 to 2147483647 for \"spine_links\", found 4294967298"},
      {"spine links out of range", "{\"spine_links\": @5}", "spine_links: expected 1 to 4, got 5"},
      {"spine links a fraction", "{\"spine_links\": @2.5}",
       "expected a whole number from -2147483648 to 2147483647 for \"spine_links\", found 2.5"},
      {"fingers negative", "{\"fingers\": @-1}", "fingers: expected 0 to 5, got -1"},
      {"toes as text", "{\"toes\": @\"3\"}", "expected a whole number from -2147483648 to 2147483647 for \"toes\", found \"3\""},
      {"root name with a space", "{\"root_name\": @\"Bip 01\"}",
       "root_name: expected a non-empty name without spaces (Bip01, Bip001), got 'Bip 01'"},
      {"root name a number", "{\"root_name\": @7}", "expected a string for \"root_name\", found 7"},
      {"type", "{\"type\": @\"robot\"}", "expected \"biped\" for \"type\", found \"robot\""},
      {"not an object", "@[1.75]", "expected a JSON object describing a Biped character, found [1.75]"},
      {"syntax", "{\"height\": 1.6,\n @}", "expected valid JSON, found a syntax error (syntax error while parsing object key - "
                                          "unexpected '}'; expected string literal)"},
      {"proportions not an object", "{\"proportions\": @[0.5]}",
       "expected a JSON object describing fractions of the height (shoulder_height, hip_height, upper_arm, ...) for "
       "\"proportions\", found [0.5]"},
      {"unknown proportion", "{\"proportions\": {\"hand\": 0.1, @\"neck\": 0.1}}",
       "expected one of ankle_height, chin_height, foot_length, forearm, hand, hip_height, hip_width, knee_height, shoulder_height, "
       "shoulder_width, upper_arm, found \"neck\""},
      {"proportion above 1", "{\"proportions\": {\"upper_arm\": @2}}",
       "proportions.upper_arm: expected a fraction of the height in (0, 1), got 2.000000"},
      {"proportion a float cannot hold", "{\"proportions\": {\"hand\": @1e-300}}",
       "expected a number a float can hold (0, or a magnitude from 1.2e-38 to 3.4e38) for \"proportions.hand\", found 1e-300"},
      {"knee above the hips", "{\"proportions\": @{\"knee_height\": 0.6}}",
       "proportions: expected ankle < knee < hip < shoulder < chin heights"},
  };
  expectErrors("biped", [](const std::string& p) { readBipedJson(p); }, cases);
}

TEST(CharacterJson, NotAFileIsAnError) {
  EXPECT_NE(error([&] { readBipedJson("/nonexistent/c.json"); }).find("/nonexistent/c.json: cannot open"), std::string::npos);
}

}  // namespace
}  // namespace kine::formats
