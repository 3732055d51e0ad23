#include "formats/json_input.h"

#include <map>

#include <cerrno>
#include <cfloat>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <system_error>

#include "formats/input_error.h"

namespace kine::formats {


std::string keyPosition(const std::string& text, const std::string& key) {
  const std::size_t at = text.find("\"" + key + "\"");
  return lineColumn(text, at == std::string::npos ? 0 : at);
}

namespace {

// Builds the values as nlohmann's own DOM parser does (the last of duplicate keys wins), and
// also keeps the error's position and refuses nesting deeper than kMaxJsonDepth (real files
// nest a few levels; a deep one would only exhaust memory or, later, the stack).
class DomBuilder final : public nlohmann::json_sax<nlohmann::json> {
 public:
  nlohmann::json root;
  bool too_deep = false;
  bool duplicate = false;      // a key given twice in one object
  std::size_t keys_seen = 0;   // keys parsed, the duplicate last
  bool errored = false;
  std::size_t error_position = 0;
  std::string error_token;
  int error_id = 0;
  std::string error_what;

  bool null() override { return add(nullptr) != nullptr; }
  bool boolean(bool v) override { return add(v) != nullptr; }
  bool number_integer(number_integer_t v) override { return add(v) != nullptr; }
  bool number_unsigned(number_unsigned_t v) override { return add(v) != nullptr; }
  bool number_float(number_float_t v, const string_t&) override { return add(v) != nullptr; }
  bool string(string_t& v) override { return add(std::move(v)) != nullptr; }
  bool binary(binary_t& v) override { return add(nlohmann::json::binary(std::move(v))) != nullptr; }
  bool start_object(std::size_t) override { return open(nlohmann::json::object()); }
  bool key(string_t& k) override {
    ++keys_seen;
    if (stack_.back()->contains(k)) {  // ambiguous: which of the two did the writer mean?
      duplicate = true;
      return false;
    }
    member_ = &(*stack_.back())[k];
    return true;
  }
  bool end_object() override {
    stack_.pop_back();
    return true;
  }
  bool start_array(std::size_t) override { return open(nlohmann::json::array()); }
  bool end_array() override {
    stack_.pop_back();
    return true;
  }
  bool parse_error(std::size_t position, const std::string& last_token, const nlohmann::json::exception& ex) override {
    errored = true;
    error_position = position;
    error_token = last_token;
    error_id = ex.id;
    error_what = ex.what();
    return false;
  }

 private:
  template <class Value>
  nlohmann::json* add(Value&& v) {
    if (stack_.empty()) {
      root = std::forward<Value>(v);
      return &root;
    }
    nlohmann::json& top = *stack_.back();
    if (top.is_array()) {
      top.push_back(std::forward<Value>(v));
      return &top.back();
    }
    *member_ = std::forward<Value>(v);
    return member_;
  }
  bool open(nlohmann::json container) {
    if (static_cast<int>(stack_.size()) >= kMaxJsonDepth) {
      too_deep = true;
      return false;
    }
    stack_.push_back(add(std::move(container)));
    return true;
  }
  std::vector<nlohmann::json*> stack_;
  nlohmann::json* member_ = nullptr;
};

// Where nesting first passes the limit (the text is valid JSON up to there).
std::size_t tooDeepAt(const std::string& text) {
  int depth = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '"') {
      for (++i; i < text.size() && text[i] != '"'; ++i) {
        if (text[i] == '\\') ++i;
      }
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxJsonDepth) return i;
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return 0;
}

// The n-th key of the text (1-based, in text order: a string followed by ':') and the offset
// where the same key was first written in its object; the text is valid JSON up to there.
struct KeyPlace {
  std::size_t at = 0, first = 0;
  std::string key;
};
KeyPlace nthKey(const std::string& text, std::size_t n) {
  std::vector<std::map<std::string, std::size_t>> objects;
  std::size_t seen = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '{') objects.emplace_back();
    if (c == '}' && !objects.empty()) objects.pop_back();
    if (c != '"') continue;
    const std::size_t start = i;
    for (++i; i < text.size() && text[i] != '"'; ++i) {
      if (text[i] == '\\') ++i;
    }
    std::size_t after = i + 1;
    while (after < text.size() && (text[after] == ' ' || text[after] == '\t' || text[after] == '\n' || text[after] == '\r')) ++after;
    if (after >= text.size() || text[after] != ':' || objects.empty()) continue;
    std::string key;
    try {
      key = nlohmann::json::parse(text.substr(start, i + 1 - start)).get<std::string>();
    } catch (const nlohmann::json::exception&) {
      key = text.substr(start + 1, i - start - 1);
    }
    const auto [it, fresh] = objects.back().emplace(key, start);
    if (++seen == n) return {start, it->second, key};
  }
  return {};
}

}  // namespace

nlohmann::json parseJson(const std::string& text, const std::string& path) {
  DomBuilder dom;
  bool ok = false;
  try {
    ok = nlohmann::json::sax_parse(text, &dom, nlohmann::json::input_format_t::json, /*strict=*/true);
  } catch (const nlohmann::json::exception& e) {  // not expected: the builder keeps errors
    throw InputError(path + ": expected valid JSON, found an error (" + printable(e.what()) + ")");
  }
  if (ok) return std::move(dom.root);
  if (dom.too_deep) {
    throw InputError(path + ":" + lineColumn(text, tooDeepAt(text)) + ": expected at most " + std::to_string(kMaxJsonDepth) +
                     " nested arrays and objects, found more");
  }
  if (dom.duplicate) {
    const KeyPlace place = nthKey(text, dom.keys_seen);
    throw InputError(path + ":" + lineColumn(text, place.at) + ": expected each key once in an object, found \"" + printable(place.key) +
                     "\" again (first at " + lineColumn(text, place.first) + ")");
  }
  if (dom.errored && dom.error_id == 406) {  // a number past the range of a double (1e400)
    const std::size_t start = dom.error_position >= dom.error_token.size() ? dom.error_position - dom.error_token.size() : 0;
    throw InputError(path + ":" + lineColumn(text, start) + ": expected a number a double can hold, found " +
                     printable(dom.error_token.substr(0, 40)));
  }
  // "[json.exception.parse_error.101] parse error at line 3, column 14: syntax error ..."
  const std::string& what = dom.error_what;
  const std::size_t cut = what.find(": ", what.find("parse error"));
  std::string reason = cut == std::string::npos ? what : what.substr(cut + 2);
  // nlohmann quotes all it read of the last token ("last read: '...'"): at most a short excerpt.
  if (reason.size() > 160) reason = reason.substr(0, 160) + "...";
  throw InputError(path + ":" + lineColumn(text, dom.error_position == 0 ? 0 : dom.error_position - 1) +
                   ": expected valid JSON, found a syntax error (" + printable(reason) + ")");
}

// ---- Positions of values, found again in the text --------------------------------------------

namespace {

bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }
std::size_t skipSpace(std::string_view t, std::size_t i) {
  while (i < t.size() && isSpace(t[i])) ++i;
  return i;
}

unsigned hex4(std::string_view t, std::size_t i) {
  unsigned v = 0;
  for (std::size_t k = i; k < i + 4 && k < t.size(); ++k) {
    const char c = t[k];
    v = v * 16 + static_cast<unsigned>(c >= '0' && c <= '9' ? c - '0' : c >= 'a' && c <= 'f' ? c - 'a' + 10 : c >= 'A' && c <= 'F' ? c - 'A' + 10 : 0);
  }
  return v;
}

void appendUtf8(std::string& out, unsigned cp) {
  if (cp < 0x80) {
    out += static_cast<char>(cp);
  } else if (cp < 0x800) {
    out += static_cast<char>(0xC0 | (cp >> 6));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else if (cp < 0x10000) {
    out += static_cast<char>(0xE0 | (cp >> 12));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else {
    out += static_cast<char>(0xF0 | (cp >> 18));
    out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  }
}

// t[i] is the opening quote; returns the index past the closing one, the decoded text in *out.
std::size_t scanString(std::string_view t, std::size_t i, std::string* out) {
  for (++i; i < t.size() && t[i] != '"';) {
    if (t[i] != '\\' || i + 1 >= t.size()) {
      if (out) *out += t[i];
      ++i;
      continue;
    }
    const char e = t[i + 1];
    if (e != 'u') {
      if (out) *out += e == 'n' ? '\n' : e == 't' ? '\t' : e == 'r' ? '\r' : e == 'b' ? '\b' : e == 'f' ? '\f' : e;
      i += 2;
      continue;
    }
    unsigned cp = hex4(t, i + 2);
    i += 6;
    if (cp >= 0xD800 && cp <= 0xDBFF && i + 1 < t.size() && t[i] == '\\' && t[i + 1] == 'u') {
      const unsigned low = hex4(t, i + 2);
      if (low >= 0xDC00 && low <= 0xDFFF) {
        cp = 0x10000 + ((cp - 0xD800) << 10) + (low - 0xDC00);
        i += 6;
      }
    }
    if (out) appendUtf8(*out, cp);
  }
  return i < t.size() ? i + 1 : i;
}

// Past the value starting at t[i] (without recursion: the text may nest deeply).
std::size_t skipValue(std::string_view t, std::size_t i) {
  if (i >= t.size()) return i;
  if (t[i] == '"') return scanString(t, i, nullptr);
  if (t[i] == '{' || t[i] == '[') {
    int depth = 0;
    while (i < t.size()) {
      const char c = t[i];
      if (c == '"') {
        i = scanString(t, i, nullptr);
        continue;
      }
      if (c == '{' || c == '[') ++depth;
      if ((c == '}' || c == ']') && --depth == 0) return i + 1;
      ++i;
    }
    return i;
  }
  while (i < t.size() && !isSpace(t[i]) && t[i] != ',' && t[i] != '}' && t[i] != ']') ++i;
  return i;
}

}  // namespace

std::size_t JsonDocument::offsetOf(const std::vector<JsonStep>& steps, bool wantKey) const {
  const std::string_view t = text_;
  std::size_t at = skipSpace(t, t.substr(0, 3) == "\xEF\xBB\xBF" ? 3 : 0);
  for (std::size_t s = 0; s < steps.size(); ++s) {
    const JsonStep& step = steps[s];
    if (at >= t.size()) break;
    std::optional<std::size_t> found;
    if (!step.is_index && t[at] == '{') {
      for (std::size_t i = skipSpace(t, at + 1); i < t.size() && t[i] == '"';) {
        std::string key;
        const std::size_t keyAt = i;
        i = skipSpace(t, scanString(t, i, &key));
        if (i < t.size() && t[i] == ':') i = skipSpace(t, i + 1);
        if (key == step.key) found = wantKey && s + 1 == steps.size() ? keyAt : i;  // the last duplicate is the one parsed
        i = skipSpace(t, skipValue(t, i));
        if (i >= t.size() || t[i] != ',') break;
        i = skipSpace(t, i + 1);
      }
    } else if (step.is_index && t[at] == '[') {
      std::size_t i = skipSpace(t, at + 1);
      for (std::size_t n = 0; i < t.size() && t[i] != ']'; ++n) {
        if (n == step.index) {
          found = i;
          break;
        }
        i = skipSpace(t, skipValue(t, i));
        if (i >= t.size() || t[i] != ',') break;
        i = skipSpace(t, i + 1);
      }
    }
    if (!found) break;  // not reached: the nearest enclosing value it is
    at = *found;
  }
  return at;
}

JsonDocument::JsonDocument(std::string path) : JsonDocument(path, readText(path)) {}

JsonDocument::JsonDocument(std::string path, std::string text)
    : path_(std::move(path)), text_(std::move(text)), json_(parseJson(text_, path_)) {}

// ---- Nodes -------------------------------------------------------------------------------------

namespace {

std::string formatNumber(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

std::string describeJson(const nlohmann::json& v) {
  switch (v.type()) {
    case nlohmann::json::value_t::object:
      return v.empty() ? "an empty object" : "an object";
    case nlohmann::json::value_t::array: {
      bool flat = v.size() <= 4;
      for (const nlohmann::json& e : v) flat = flat && e.is_primitive() && !e.is_string();
      if (flat && !v.empty()) return v.dump();  // [0.1, 1, 0.4]: short and not nested
      return v.empty() ? "an empty array" : "an array of " + std::to_string(v.size()) + (v.size() == 1 ? " value" : " values");
    }
    case nlohmann::json::value_t::string: {
      const std::string& s = v.get_ref<const std::string&>();
      if (s.size() <= 40) return v.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
      std::size_t cut = 40;
      while (cut > 0 && (static_cast<unsigned char>(s[cut]) & 0xC0) == 0x80) --cut;  // not inside a UTF-8 sequence
      return nlohmann::json(s.substr(0, cut)).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "...";
    }
    case nlohmann::json::value_t::binary:
      return "binary data";
    case nlohmann::json::value_t::discarded:
      return "nothing";
    default:
      return v.dump();  // null, true, false, numbers as the shortest text that reads back
  }
}

std::string JsonNode::name() const {
  std::string n;
  for (const JsonStep& s : steps_) {
    if (s.is_index) {
      n += "[" + std::to_string(s.index) + "]";
    } else {
      n += (n.empty() ? "" : ".") + printable(s.key);
    }
  }
  return n;
}

std::string JsonNode::where() const {
  return document_->path() + ":" + lineColumn(document_->text(), document_->offsetOf(steps_));
}

std::string JsonNode::keyWhere() const {
  return document_->path() + ":" + lineColumn(document_->text(), document_->offsetOf(steps_, true));
}

std::string JsonNode::describe() const { return describeJson(*value_); }

void JsonNode::fail(const std::string& expected, const std::string& found) const {
  const std::string n = name();
  throw InputError(where() + ": expected " + expected + (n.empty() ? "" : " for \"" + n + "\"") + ", found " + found);
}

void JsonNode::failPlain(const std::string& expected, const std::string& found) const {
  throw InputError(where() + ": expected " + expected + ", found " + found);
}

JsonNode JsonNode::child(const nlohmann::json* value, JsonStep step) const {
  std::vector<JsonStep> steps = steps_;
  steps.push_back(std::move(step));
  return JsonNode(document_, value, std::move(steps));
}

JsonNode JsonNode::operator[](const std::string& key) const {
  expectObject("an object");
  const auto it = value_->find(key);
  if (it == value_->end()) {
    const std::string n = name();
    failPlain("a \"" + printable(key) + "\" field in " + (n.empty() ? "the top-level object" : "\"" + n + "\""), "none");
  }
  return child(&*it, JsonStep{key, 0, false});
}

std::optional<JsonNode> JsonNode::find(const std::string& key) const {
  if (!value_->is_object()) return std::nullopt;
  const auto it = value_->find(key);
  if (it == value_->end()) return std::nullopt;
  return child(&*it, JsonStep{key, 0, false});
}

JsonNode JsonNode::operator[](std::size_t index) const {
  expectArray("an array");
  if (index >= value_->size()) fail("at least " + std::to_string(index + 1) + " values", describe());
  return child(&(*value_)[index], JsonStep{"", index, true});
}

std::vector<std::string> JsonNode::keys() const {
  std::vector<std::string> k;
  if (value_->is_object()) {
    for (auto it = value_->begin(); it != value_->end(); ++it) k.push_back(it.key());
  }
  return k;
}

void JsonNode::expectObject(const std::string& what) const {
  if (!value_->is_object()) fail(what, describe());
}

void JsonNode::expectArray(const std::string& what) const {
  if (!value_->is_array()) fail(what, describe());
}

void JsonNode::expectArray(const std::string& what, std::size_t count) const {
  if (!value_->is_array() || value_->size() != count) fail(what, describe());
}

float JsonNode::real(double lo, double hi, const std::string& unit) const {
  const std::string expected = "a number" + (unit.empty() ? std::string() : " of " + unit) + " from " + formatNumber(lo) + " to " + formatNumber(hi);
  if (!value_->is_number()) fail(expected, describe());
  const double v = value_->get<double>();
  if (!(v >= lo && v <= hi)) fail(expected, describe());
  return real();
}

float JsonNode::real() const {
  const std::string expected = "a number a float can hold (0, or a magnitude from 1.2e-38 to 3.4e38)";
  if (!value_->is_number()) fail("a number", describe());
  const double v = value_->get<double>();
  const double magnitude = std::fabs(v);
  // Past FLT_MAX a float is infinite; below FLT_MIN it loses its digits or becomes 0.
  if (!std::isfinite(v) || magnitude > FLT_MAX || (magnitude != 0.0 && magnitude < FLT_MIN)) fail(expected, describe());
  return static_cast<float>(v);
}

std::int64_t JsonNode::integer(std::int64_t lo, std::int64_t hi) const {
  const std::string expected = "a whole number from " + std::to_string(lo) + " to " + std::to_string(hi);
  if (value_->is_number_unsigned()) {
    const auto u = value_->get<std::uint64_t>();
    if (hi < 0 || u > static_cast<std::uint64_t>(hi) || static_cast<std::int64_t>(u) < lo) fail(expected, describe());
    return static_cast<std::int64_t>(u);
  }
  if (!value_->is_number_integer()) fail(expected, describe());
  const auto i = value_->get<std::int64_t>();
  if (i < lo || i > hi) fail(expected, describe());
  return i;
}

int JsonNode::integer() const {
  return static_cast<int>(integer(std::numeric_limits<int>::min(), std::numeric_limits<int>::max()));
}

std::uint64_t JsonNode::unsignedInteger() const {
  if (!value_->is_number_unsigned()) fail("a whole number from 0 to 18446744073709551615", describe());
  return value_->get<std::uint64_t>();
}

std::string JsonNode::string() const {
  if (!value_->is_string()) fail("a string", describe());
  return value_->get<std::string>();
}

bool JsonNode::boolean() const {
  if (!value_->is_boolean()) fail("true or false", describe());
  return value_->get<bool>();
}

void OptionFields::rethrow(const std::exception& error) const {
  const std::string message = printable(error.what());
  const std::string option = message.substr(0, message.find(':'));
  // The last field of that name: a name given twice (a duplicate) is the second's mistake.
  for (auto it = fields_.rbegin(); it != fields_.rend(); ++it) {
    if (it->first == option) throw InputError(it->second.where() + ": " + message);
  }
  throw InputError(document_->path() + ": " + message);
}

}  // namespace kine::formats
