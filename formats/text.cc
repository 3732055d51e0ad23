#include "formats/text.h"

#include <cstdint>

namespace kine::formats {

namespace {

// The length of the well-formed UTF-8 sequence at text[i] (1 to 4), or 0 if none starts there
// (the Unicode standard's table 3-7).
std::size_t sequenceAt(std::string_view text, std::size_t i) {
  const auto b = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char c = b(i);
  if (c < 0x80) return 1;
  std::size_t n = 0;
  unsigned char lo = 0x80, hi = 0xbf;
  if (c >= 0xc2 && c <= 0xdf) n = 2;
  else if (c == 0xe0) n = 3, lo = 0xa0;
  else if (c >= 0xe1 && c <= 0xec) n = 3;
  else if (c == 0xed) n = 3, hi = 0x9f;
  else if (c >= 0xee && c <= 0xef) n = 3;
  else if (c == 0xf0) n = 4, lo = 0x90;
  else if (c >= 0xf1 && c <= 0xf3) n = 4;
  else if (c == 0xf4) n = 4, hi = 0x8f;
  else return 0;
  if (i + n > text.size()) return 0;
  if (b(i + 1) < lo || b(i + 1) > hi) return 0;
  for (std::size_t k = 2; k < n; ++k) {
    if (b(i + k) < 0x80 || b(i + k) > 0xbf) return 0;
  }
  return n;
}

constexpr const char* kReplacement = "\xef\xbf\xbd";  // U+FFFD

}  // namespace

std::string validUtf8(std::string_view text, bool xml) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t n = sequenceAt(text, i);
    const auto c = static_cast<unsigned char>(text[i]);
    // XML 1.0 forbids U+FFFE and U+FFFF too (EF BF BE, EF BF BF).
    const bool nonCharacter = n == 3 && c == 0xef && static_cast<unsigned char>(text[i + 1]) == 0xbf && static_cast<unsigned char>(text[i + 2]) >= 0xbe;
    if (n == 0 || (xml && ((c < 0x20 && c != '\t' && c != '\n' && c != '\r') || nonCharacter))) {
      out += kReplacement;
      i += nonCharacter ? 3 : 1;
      continue;
    }
    out.append(text.substr(i, n));
    i += n;
  }
  return out;
}

std::string terminalText(std::string_view text) {
  static const char* const kHex = "0123456789abcdef";
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t n = sequenceAt(text, i);
    auto c = static_cast<unsigned char>(text[i]);
    // C1 controls (U+0080 to U+009F, C2 80 to C2 9F) drive some terminals as ESC does.
    const bool c1 = n == 2 && c == 0xc2 && static_cast<unsigned char>(text[i + 1]) <= 0x9f;
    if (n == 0 || c < 0x20 || c == 0x7f || c1) {
      if (c1) {
        out += "\\xc2";
        c = static_cast<unsigned char>(text[i + 1]);
        ++i;
      }
      out += "\\x";
      out += kHex[c >> 4];
      out += kHex[c & 15];
      ++i;
      continue;
    }
    out.append(text.substr(i, n));
    i += n;
  }
  return out;
}

}  // namespace kine::formats
