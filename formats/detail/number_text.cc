#include "formats/detail/number_text.h"

#include <charconv>
#include <cmath>
#include <cstring>

namespace kine::formats::detail {

char* writeNumber(char* p, double v) {
  if (!(std::fabs(v) < 1e12)) return std::to_chars(p, p + 32, v, std::chars_format::fixed, 6).ptr;
  const double scaled = v * 1e6;
  const long long n = static_cast<long long>(scaled + (scaled < 0 ? -0.5 : 0.5));
  static constexpr char kPairs[] =
      "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
      "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
      "8081828384858687888990919293949596979899";
  char digits[24];
  char* d = digits + sizeof digits;
  unsigned long long u = n < 0 ? static_cast<unsigned long long>(-n) : static_cast<unsigned long long>(n);
  unsigned frac = static_cast<unsigned>(u % 1000000);
  u /= 1000000;
  for (int k = 0; k < 3; ++k) {
    d -= 2;
    std::memcpy(d, kPairs + 2 * (frac % 100), 2);
    frac /= 100;
  }
  *--d = '.';
  while (u >= 100) {
    d -= 2;
    std::memcpy(d, kPairs + 2 * (u % 100), 2);
    u /= 100;
  }
  if (u >= 10) {
    d -= 2;
    std::memcpy(d, kPairs + 2 * u, 2);
  } else {
    *--d = static_cast<char>('0' + u);
  }
  if (n < 0) *--d = '-';
  const std::size_t len = static_cast<std::size_t>(digits + sizeof digits - d);
  std::memcpy(p, d, len);
  return p + len;
}

void appendNumber(std::string& out, double v) {
  char buf[40];
  out.append(buf, writeNumber(buf, v));
}

}  // namespace kine::formats::detail
