// The one JSON input layer: every JSON file kine reads (scene, character, action, batch manifest
// and jobs, done markers, crowd library, a glTF's JSON, a retarget map) is parsed here, strictly,
// into documents whose values know where they are written, so that every error reads
// "file:line:column: expected X for "field", found Y" on one line (an InputError, exit 2 in the
// CLI). Reading the file itself is formats/input_file.h's job.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "formats/input_file.h"

namespace kine::formats {

std::string keyPosition(const std::string& text, const std::string& key);   // where "key" is first written
// Parses strictly (nothing after the value, at most kMaxJsonDepth nested arrays and objects);
// every error of the JSON library becomes an InputError "file:line:column: expected ..., found ...".
nlohmann::json parseJson(const std::string& text, const std::string& path);  // throws InputError
inline constexpr int kMaxJsonDepth = 128;

// One step from a document's root towards a value: an object member or an array element.
struct JsonStep {
  std::string key;
  std::size_t index = 0;
  bool is_index = false;
};

class JsonDocument;

// A value in a parsed document with the way to it, so that errors name the file, the line and
// column where the value is written, and the field ("scene.door_size[1]"). Cheap to copy;
// valid while its document lives. Every check throws InputError.
class JsonNode {
 public:
  const nlohmann::json& json() const { return *value_; }
  std::string name() const;   // "character.height", "actions[3].joints.Bip01 R UpperArm.abduction"; "" at the root
  std::string where() const;     // "file:line:column" of the value
  std::string keyWhere() const;  // of its key, for a member of an object (else where())

  bool has(const std::string& key) const { return value_->is_object() && value_->contains(key); }
  JsonNode operator[](const std::string& key) const;           // a required member of an object
  std::optional<JsonNode> find(const std::string& key) const;  // an optional member
  JsonNode operator[](std::size_t index) const;                // an element of an array (checked)
  std::size_t size() const { return value_->size(); }
  std::vector<std::string> keys() const;                       // an object's member names (sorted)

  void expectObject(const std::string& what) const;                    // "an object of ..." for the message
  void expectArray(const std::string& what, std::size_t count) const;  // exactly count elements
  void expectArray(const std::string& what) const;                     // any length

  // A number in [lo, hi] (it must also fit a float); unit is said in the message ("metres").
  float real(double lo, double hi, const std::string& unit = "") const;
  float real() const;  // any number a float can hold
  // A whole number in [lo, hi] (written without a fraction or exponent: 3, not 3.0 or 3e0).
  std::int64_t integer(std::int64_t lo, std::int64_t hi) const;
  int integer() const;  // any whole number an int can hold
  std::uint64_t unsignedInteger() const;  // 0 to 2^64 - 1
  std::string string() const;
  bool boolean() const;

  // "where: expected <expected> for "<name>", found <found>".
  [[noreturn]] void fail(const std::string& expected, const std::string& found) const;
  // "where: expected <expected>, found <found>" (the name is said in expected, or not needed).
  [[noreturn]] void failPlain(const std::string& expected, const std::string& found) const;
  // What this value is, for "found ...": the number or string as written (shortened), true,
  // false, null, "an object", "an array of 3 values".
  std::string describe() const;

 private:
  friend class JsonDocument;
  JsonNode(const JsonDocument* document, const nlohmann::json* value, std::vector<JsonStep> steps)
      : document_(document), value_(value), steps_(std::move(steps)) {}
  JsonNode child(const nlohmann::json* value, JsonStep step) const;

  const JsonDocument* document_;
  const nlohmann::json* value_;
  std::vector<JsonStep> steps_;
};

// A JSON file read (readText) and parsed (parseJson). Positions are found again in the text only
// when an error needs one, so reading keeps nothing but the parsed values.
class JsonDocument {
 public:
  explicit JsonDocument(std::string path);       // reads the file
  JsonDocument(std::string path, std::string text);
  JsonDocument(const JsonDocument&) = delete;    // nodes point into it
  JsonDocument& operator=(const JsonDocument&) = delete;

  JsonNode root() const { return JsonNode(this, &json_, {}); }
  const std::string& path() const { return path_; }
  const std::string& text() const { return text_; }
  // Byte offset of the value reached by steps, or of its key (the last of duplicate keys, as
  // the parser keeps); of the nearest enclosing value when the text does not have it.
  std::size_t offsetOf(const std::vector<JsonStep>& steps, bool key = false) const;

 private:
  std::string path_, text_;
  nlohmann::json json_;
};

// How a JSON value reads in a message (see JsonNode::describe).
std::string describeJson(const nlohmann::json& value);

// The fields a reader took options from, under the names their validator uses in its
// std::invalid_argument messages ("spine_links: expected 1 to 4, got 5", "door scene
// knob_inset: ..."), so that such an error becomes an InputError at the field's position.
class OptionFields {
 public:
  explicit OptionFields(const JsonDocument& document) : document_(&document) {}
  void add(std::string option, const JsonNode& node) { fields_.emplace_back(std::move(option), node); }
  [[noreturn]] void rethrow(const std::exception& error) const;

 private:
  const JsonDocument* document_;
  std::vector<std::pair<std::string, JsonNode>> fields_;
};

}  // namespace kine::formats
