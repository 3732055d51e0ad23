#include "formats/detail/json_text.h"

#include <fstream>
#include <sstream>

#include "formats/input_error.h"

namespace kine::formats::detail {

std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open the file");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string position(const std::string& text, std::size_t offset) {
  int line = 1, column = 1;
  for (std::size_t i = 0; i < offset && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return std::to_string(line) + ":" + std::to_string(column);
}

std::string keyPosition(const std::string& text, const std::string& key) {
  const std::size_t at = text.find("\"" + key + "\"");
  return position(text, at == std::string::npos ? 0 : at);
}

nlohmann::json parseJson(const std::string& text, const std::string& path) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    std::string what = e.what();
    const std::size_t cut = what.find(": ", what.find("parse error"));
    throw InputError(path + ":" + position(text, e.byte == 0 ? 0 : e.byte - 1) + ": expected valid JSON, found a syntax error (" +
                     (cut == std::string::npos ? what : what.substr(cut + 2)) + ")");
  }
}

}  // namespace kine::formats::detail
