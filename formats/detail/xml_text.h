// Text inside SVG (XML) elements and attributes: valid UTF-8 without the control characters
// XML forbids (formats/text.h), and the five characters XML reserves escaped.
#pragma once

#include <string>

#include "formats/text.h"

namespace kine::formats::detail {

inline std::string escapeXml(const std::string& text) {
  const std::string s = validUtf8(text, true);
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    if (c == '&') out += "&amp;";
    else if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '"') out += "&quot;";
    else if (c == '\'') out += "&apos;";
    else out += c;
  }
  return out;
}

}  // namespace kine::formats::detail
