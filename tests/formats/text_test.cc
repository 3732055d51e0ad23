// Text on its way to pictures and the terminal (formats/text.h): a table of byte sequences
// from the Unicode standard's table of well-formed UTF-8, each with the text it must become.
#include "formats/text.h"

#include <string>

#include <gtest/gtest.h>

namespace kine::formats {
namespace {

const std::string kFffd = "\xef\xbf\xbd";

TEST(Text, ValidUtf8KeepsWellFormedSequencesAndReplacesEachBadByte) {
  const struct {
    const char* name;
    std::string in, out;
  } cases[] = {
      {"ascii", "Bip01 L Hand", "Bip01 L Hand"},
      {"two bytes (é)", "caf\xc3\xa9", "caf\xc3\xa9"},
      {"three bytes (日本)", "\xe6\x97\xa5\xe6\x9c\xac", "\xe6\x97\xa5\xe6\x9c\xac"},
      {"four bytes (U+1F600)", "\xf0\x9f\x98\x80", "\xf0\x9f\x98\x80"},
      {"latin-1 é", "caf\xe9", "caf" + kFffd},
      {"lone continuation", "a\x80z", "a" + kFffd + "z"},
      {"overlong slash", "\xc0\xaf", kFffd + kFffd},
      {"overlong three bytes", "\xe0\x80\xaf", kFffd + kFffd + kFffd},
      {"surrogate", "\xed\xa0\x80", kFffd + kFffd + kFffd},
      {"past U+10FFFF", "\xf4\x90\x80\x80", kFffd + kFffd + kFffd + kFffd},
      {"truncated at the end", "ab\xe2\x82", "ab" + kFffd + kFffd},
      {"0xFF", "\xff", kFffd},
      {"control kept outside XML", "a\x1b" "b", "a\x1b" "b"},
  };
  for (const auto& c : cases) EXPECT_EQ(validUtf8(c.in), c.out) << c.name;
}

TEST(Text, XmlTextHasNoForbiddenControlCharacters) {
  EXPECT_EQ(validUtf8(std::string("a\x1b\x01") + '\0' + "\t\n\r", true), "a" + kFffd + kFffd + kFffd + "\t\n\r");
  EXPECT_EQ(validUtf8("\xef\xbf\xbe\xef\xbf\xbf\xef\xbf\xbd", true), kFffd + kFffd + kFffd);  // U+FFFE, U+FFFF are no XML
}

TEST(Text, TerminalTextEscapesControlBytesAndBadBytes) {
  EXPECT_EQ(terminalText("mixamorig:Hips"), "mixamorig:Hips");
  EXPECT_EQ(terminalText("\x1b[31mred"), "\\x1b[31mred");
  EXPECT_EQ(terminalText(std::string("a") + '\0' + "\x7f\n"), "a\\x00\\x7f\\x0a");
  EXPECT_EQ(terminalText("caf\xe9 \xe6\x97\xa5"), "caf\\xe9 \xe6\x97\xa5");
  EXPECT_EQ(terminalText("a\xc2\x9b" "31m \xc2\xa0"), "a\\xc2\\x9b31m \xc2\xa0");  // C1 CSI escaped, a no-break space kept
}

}  // namespace
}  // namespace kine::formats
