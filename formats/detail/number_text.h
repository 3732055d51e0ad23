// Fast fixed-point number text for the writers whose output is nothing but numbers (BVH motion
// lines): %.6f by hand, about ten times cheaper than std::to_chars(fixed, 6).
#pragma once

#include <string>

namespace kine::formats::detail {

// %.6f of `v` into `p` (at least 40 bytes free); returns the end. Rounds v * 1e6 to the nearest
// integer (the last digit can differ from printf's in exact halfway cases, below the text's
// precision anyway); |v| >= 1e12 and non-finite values go through std::to_chars.
char* writeNumber(char* p, double v);
void appendNumber(std::string& out, double v);

}  // namespace kine::formats::detail
