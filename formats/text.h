// Text from files and file names on its way to places with rules: a picture's caption (SVG
// and cairo take only valid UTF-8; XML 1.0 no control characters) and the terminal (a raw
// escape byte in a joint name would drive the user's terminal). Bytes are never trusted to
// be UTF-8: names come from BVH and glTF files and from the file system.
#pragma once

#include <string>
#include <string_view>

namespace kine::formats {

// `text` as valid UTF-8: each byte that does not begin a well-formed sequence (overlong,
// surrogate, past U+10FFFF, truncated) becomes U+FFFD, as the Unicode standard recommends.
// With `xml`, the control characters XML 1.0 forbids (all below U+0020 but tab, newline and
// carriage return) become U+FFFD too.
std::string validUtf8(std::string_view text, bool xml = false);

// `text` as one safe line for a terminal: control bytes, DEL and bytes that are not part of
// valid UTF-8 written \xNN; valid multi-byte characters (names in Japanese) kept.
std::string terminalText(std::string_view text);

}  // namespace kine::formats
