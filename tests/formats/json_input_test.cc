// The JSON input layer every JSON reader stands on (formats/json_input.h): syntax and range
// errors at their file, line and column, values that know their field.
#include "formats/json_input.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>

#include <gtest/gtest.h>

#include "formats/input_error.h"

namespace kine::formats {
namespace {

std::string error(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

// A file on disk, read by JsonDocument as every reader reads one: a file that does not parse,
// and a value of the wrong kind in one that does, are named at their line and column.
TEST(JsonFile, ABadFileIsNamedAtItsLineAndColumn) {
  const std::string dir = testing::TempDir() + "kine-json-file-" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  const std::string broken = dir + "/broken.json", wrong = dir + "/wrong.json";
  std::ofstream(broken) << "{\n  \"height\": 1.6,\n  \"fingers\": }\n";
  std::ofstream(wrong) << "{\n  \"entries\": [\n    {\"file\": 7}\n  ]\n}\n";
  EXPECT_EQ(error([&] { const JsonDocument d(broken); }).rfind(broken + ":3:14: expected valid JSON, found a syntax error", 0), 0u);
  const JsonDocument d(wrong);
  EXPECT_EQ(error([&] { d.root()["entries"][0]["file"].string(); }), wrong + ":3:14: expected a string for \"entries[0].file\", found 7");
  EXPECT_EQ(error([&] { const JsonDocument missing(dir + "/none.json"); }).rfind(dir + "/none.json: cannot open the file", 0), 0u);
  std::filesystem::remove_all(dir);
}

// ---- Parsing --------------------------------------------------------------------------------

struct SyntaxCase {
  const char* name;
  std::string text;
  std::string message;  // after "f.json:"
};

TEST(JsonSyntax, ErrorsGiveLineColumnAndWhat) {
  std::string deep;
  for (int k = 0; k < kMaxJsonDepth + 1; ++k) deep += "[";
  const SyntaxCase cases[] = {
      {"empty", "", "1:1: expected valid JSON, found a syntax error (syntax error while parsing value - unexpected end of input; "
                    "expected '[', '{', or a literal)"},
      {"missing value", "{\n  \"height\": 1.6,\n  \"fingers\": }", "3:14: expected valid JSON, found a syntax error"},
      {"trailing text", "{\"a\": 1}\n x", "2:2: expected valid JSON, found a syntax error"},
      {"double overflow", "{\n  \"a\": [1,\n 2, 1e400]}", "3:5: expected a number a double can hold, found 1e400"},
      {"negative overflow", "[-1.5e999]", "1:2: expected a number a double can hold, found -1.5e999"},
      {"too deep", "{\"a\": " + deep, "1:" + std::to_string(6 + kMaxJsonDepth) + ": expected at most " +
                                           std::to_string(kMaxJsonDepth) + " nested arrays and objects, found more"},
      {"NaN is not JSON", "{\"height\": NaN}", "1:12: expected valid JSON, found a syntax error"},
      {"Infinity is not JSON", "[1, -Infinity]", "1:6: expected valid JSON, found a syntax error"},
      {"control character in a string", "[\"a\nb\"]", "1:4: expected valid JSON, found a syntax error"},
      {"duplicate key", "{\n  \"height\": 1.6,\n  \"height\": 1.9}", "3:3: expected each key once in an object, found \"height\" again (first at 2:3)"},
      {"duplicate nested", "{\"a\": {\"b\": 1}, \"c\": [{\"b\": 1, \"d\": 2, \"b\": 3}]}",
       "1:40: expected each key once in an object, found \"b\" again (first at 1:24)"},
      {"duplicate spelled otherwise", "{\"ab\": 1, \"a\\u0062\": 2}", "1:11: expected each key once in an object, found \"ab\" again (first at 1:2)"},
      {"duplicate NUL key", "{\"\\u0000\": 1, \"\\u0000\": 2}", "1:15: expected each key once in an object, found \"\\u0000\" again (first at 1:2)"},
  };
  for (const SyntaxCase& c : cases) {
    const std::string message = error([&] { parseJson(c.text, "f.json"); });
    EXPECT_EQ(message.rfind("f.json:" + c.message, 0), 0u) << c.name << ": " << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << c.name << ": " << message;
  }
}

// The same key in different objects is no duplicate.
TEST(JsonSyntax, OneKeyInSeveralObjectsIsRead) {
  const nlohmann::json j = parseJson("{\"b\": 1, \"a\": {\"b\": 2}, \"c\": [{\"b\": 3}, {\"b\": 4}]}", "f.json");
  EXPECT_EQ(j["c"][1]["b"], 4);
}

// A NUL in a message (a "\u0000" in a name) no longer ends what() there.
TEST(InputErrorText, ANulDoesNotCutTheMessage) {
  const InputError e(std::string("f.json:1:2: unknown key \"a") + '\0' + "b\", expected one of c");
  EXPECT_EQ(std::string(e.what()), "f.json:1:2: unknown key \"a\\u0000b\", expected one of c");
}

TEST(JsonSyntax, NestingUpToTheLimitIsRead) {
  std::string text;
  for (int k = 0; k < kMaxJsonDepth; ++k) text += "[";
  for (int k = 0; k < kMaxJsonDepth; ++k) text += "]";
  EXPECT_NO_THROW(parseJson(text, "f.json"));
}

// ---- Values that know where they are -----------------------------------------------------------

const char* kDocument =
    "{\n"
    "  \"scene\": {\"xnob\": [0.4, \"high\", 1e39],\n"
    "            \"knob\": [0.4, 1, 0.3]},\n"  // two names, one key each
    "  \"count\": 4294967298, \"small\": 1e-45, \"neg\": -3, \"whole\": 3.0,\n"
    "  \"name\": \"0123456789012345678901234567890123456789-and-more\",\n"
    "  \"a\\nb\": true,\n"
    "  \"list\": [[1], {\"x\": {\"y\": null}}]\n"
    "}\n";

TEST(JsonNode, NamesAndPositionsFollowTheDocument) {
  const JsonDocument d("doc.json", kDocument);
  const JsonNode root = d.root();
  EXPECT_EQ(root["scene"]["knob"][2].name(), "scene.knob[2]");
  EXPECT_EQ(root["scene"]["knob"][2].where(), "doc.json:3:30");
  EXPECT_EQ(root["scene"]["knob"].keyWhere(), "doc.json:3:13");
  EXPECT_EQ(root["list"][1]["x"]["y"].where(), "doc.json:7:29");
  EXPECT_EQ(root["list"][1]["x"]["y"].name(), "list[1].x.y");
  EXPECT_EQ(root["a\nb"].name(), "a\\u000ab");  // one line, always
  EXPECT_EQ(root["a\nb"].where(), "doc.json:6:11");
}

struct ValueCase {
  const char* name;
  std::function<void(const JsonNode&)> read;
  std::string message;
};

TEST(JsonNode, ChecksSayFileLineColumnFieldExpectedAndFound) {
  const JsonDocument d("doc.json", kDocument);
  const ValueCase cases[] = {
      {"missing field", [](const JsonNode& r) { r["scene"]["door"]; },
       "doc.json:2:12: expected a \"door\" field in \"scene\", found none"},
      {"missing field at the top", [](const JsonNode& r) { r["format"]; },
       "doc.json:1:1: expected a \"format\" field in the top-level object, found none"},
      {"index past the end", [](const JsonNode& r) { r["scene"]["knob"][3]; },
       "doc.json:3:21: expected at least 4 values for \"scene.knob\", found [0.4,1,0.3]"},
      {"not an array", [](const JsonNode& r) { r["count"][0]; },
       "doc.json:4:12: expected an array for \"count\", found 4294967298"},
      {"range", [](const JsonNode& r) { r["scene"]["knob"][0].real(0.5, 3.0, "metres"); },
       "doc.json:3:22: expected a number of metres from 0.5 to 3 for \"scene.knob[0]\", found 0.4"},
      {"float underflow", [](const JsonNode& r) { r["small"].real(); },
       "doc.json:4:33: expected a number a float can hold (0, or a magnitude from 1.2e-38 to 3.4e38) for \"small\", found 1e-45"},
      {"int overflow", [](const JsonNode& r) { r["count"].integer(); },
       "doc.json:4:12: expected a whole number from -2147483648 to 2147483647 for \"count\", found 4294967298"},
      {"integer range", [](const JsonNode& r) { r["neg"].integer(0, 10); },
       "doc.json:4:47: expected a whole number from 0 to 10 for \"neg\", found -3"},
      {"a fraction is not whole", [](const JsonNode& r) { r["whole"].integer(); },
       "doc.json:4:60: expected a whole number from -2147483648 to 2147483647 for \"whole\", found 3.0"},
      {"negative unsigned", [](const JsonNode& r) { r["neg"].unsignedInteger(); },
       "doc.json:4:47: expected a whole number from 0 to 18446744073709551615 for \"neg\", found -3"},
      {"string", [](const JsonNode& r) { r["count"].string(); }, "doc.json:4:12: expected a string for \"count\", found 4294967298"},
      {"boolean", [](const JsonNode& r) { r["name"].boolean(); },
       "doc.json:5:11: expected true or false for \"name\", found \"0123456789012345678901234567890123456789\"..."},
      {"object", [](const JsonNode& r) { r["list"].expectObject("an object"); },
       "doc.json:7:11: expected an object for \"list\", found an array of 2 values"},
  };
  for (const ValueCase& c : cases) {
    EXPECT_EQ(error([&] { c.read(d.root()); }), c.message) << c.name;
  }
  EXPECT_FLOAT_EQ(d.root()["scene"]["knob"][1].real(), 1.0f);
  EXPECT_EQ(d.root()["count"].unsignedInteger(), 4294967298u);
}

TEST(JsonNode, FloatsPastAFloatAreRefused) {
  const JsonDocument d("doc.json", "{\"big\": 1e39, \"max\": 3.4e38, \"zero\": 0}");
  EXPECT_EQ(error([&] { d.root()["big"].real(); }),
            "doc.json:1:9: expected a number a float can hold (0, or a magnitude from 1.2e-38 to 3.4e38) for \"big\", found 1e+39");
  EXPECT_FLOAT_EQ(d.root()["max"].real(), 3.4e38f);
  EXPECT_EQ(d.root()["zero"].real(), 0.0f);
}

TEST(OptionFields, AValidatorsMessageLandsOnItsField) {
  const JsonDocument d("doc.json", kDocument);
  OptionFields fields(d);
  fields.add("door scene knob", d.root()["scene"]["knob"]);
  EXPECT_EQ(error([&] { fields.rethrow(std::invalid_argument("door scene knob: expected the knob on the panel")); }),
            "doc.json:3:21: door scene knob: expected the knob on the panel");
  EXPECT_EQ(error([&] { fields.rethrow(std::invalid_argument("other: expected\nsomething")); }),
            "doc.json: other: expected\\u000asomething");
}

}  // namespace
}  // namespace kine::formats
