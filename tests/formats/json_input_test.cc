// Opening input files (regular files only, a size cap) and the JSON layer every JSON reader
// stands on: syntax and range errors at their line and column, values that know their field.
#include "formats/json_input.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <future>
#include <optional>

#include <gtest/gtest.h>

#include "formats/input_error.h"

namespace kine::formats {
namespace {

namespace fs = std::filesystem;

std::string error(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

// A fresh folder per test, removed afterwards.
class InputFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) / ("kine-json-input-" + std::to_string(::getpid()) + "-" +
                                             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    ::unsetenv("KINE_MAX_INPUT_BYTES");
    fs::remove_all(dir_);
  }
  std::string write(const std::string& name, const std::string& text) const {
    const std::string path = (dir_ / name).string();
    std::ofstream(path, std::ios::binary) << text;
    return path;
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

TEST_F(InputFiles, ARegularFileIsReadWhole) {
  const std::string text("{\"a\": 1}\n\0tail", 15);
  EXPECT_EQ(readText(write("a.json", text)), text);
  EXPECT_EQ(readText(write("empty.json", "")), "");
}

TEST_F(InputFiles, AMissingFileCannotBeOpened) {
  const std::string p = path("missing.json");
  EXPECT_EQ(error([&] { readText(p); }).rfind(p + ": cannot open the file (", 0), 0u) << error([&] { readText(p); });
}

// The old reader (std::ifstream) blocked in open() until a writer came; if this one does, the
// test opens a writer itself so that it ends, and fails.
TEST_F(InputFiles, AFifoIsRefusedWithoutBlocking) {
  const std::string fifo = path("pipe.json");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  auto reading = std::async(std::launch::async, [&] { return error([&] { readText(fifo); }); });
  if (reading.wait_for(std::chrono::seconds(10)) != std::future_status::ready) {
    const int writer = ::open(fifo.c_str(), O_WRONLY | O_NONBLOCK);
    if (writer >= 0) ::close(writer);
    ADD_FAILURE() << "readText blocked on a FIFO";
  }
  EXPECT_EQ(reading.get(), fifo + ": expected a regular file, found a FIFO");
}

TEST_F(InputFiles, ADirectoryIsRefused) {
  fs::create_directories(path("folder.json"));
  EXPECT_EQ(error([&] { readText(path("folder.json")); }), path("folder.json") + ": expected a regular file, found a directory");
}

TEST_F(InputFiles, DevicesAreRefusedAlsoBehindASymlink) {
  EXPECT_EQ(error([&] { readText("/dev/null"); }), "/dev/null: expected a regular file, found a character device");
  // /dev/zero would read until memory runs out: the link's target is what counts.
  const std::string link = path("zero.json");
  fs::create_symlink("/dev/zero", link);
  EXPECT_EQ(error([&] { readText(link); }), link + ": expected a regular file, found a character device");
  // A link to a regular file is read.
  const std::string target = write("real.json", "[1]");
  fs::create_symlink(target, path("link.json"));
  EXPECT_EQ(readText(path("link.json")), "[1]");
}

TEST_F(InputFiles, TheSizeCapComesFromTheEnvironment) {
  EXPECT_EQ(kDefaultMaxInputBytes, std::uint64_t{2147483648});
  EXPECT_EQ(maxInputBytes(), kDefaultMaxInputBytes);
  const std::string ten = write("ten.json", "[1,2,3,45]");
  const std::string eleven = write("eleven.json", "[1,2,3,456]");
  ASSERT_EQ(::setenv("KINE_MAX_INPUT_BYTES", "10", 1), 0);
  EXPECT_EQ(maxInputBytes(), 10u);
  EXPECT_EQ(readText(ten), "[1,2,3,45]");  // at the cap is allowed
  EXPECT_EQ(error([&] { readText(eleven); }),
            eleven + ": expected a file of at most 10 bytes (KINE_MAX_INPUT_BYTES), found 11 bytes");
}

TEST_F(InputFiles, ABadSizeCapIsAnError) {
  const std::string file = write("a.json", "[]");
  for (const char* value : {"abc", "0", "-1", "10k", "99999999999999999999999"}) {
    ASSERT_EQ(::setenv("KINE_MAX_INPUT_BYTES", value, 1), 0);
    EXPECT_EQ(error([&] { readText(file); }),
              std::string("KINE_MAX_INPUT_BYTES: expected a whole number of bytes, at least 1, found '") + value + "'")
        << value;
  }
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
