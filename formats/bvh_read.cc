// BVH reading: the text parsed into a BvhFile (names, offsets, channels, values), with
// line:column errors; a tight loop for the motion lines, where the bytes are.
#include "formats/bvh.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <exception>
#include <stdexcept>
#include <thread>

#include "formats/input_error.h"
#include "formats/input_file.h"

namespace kine::formats {

namespace {
// Past this a value is no motion (and 1e308 would overflow once scaled into floats).
constexpr double kLargestValue = 1e30;
// A frame time from a megahertz to an hour: sub-normal and absurd times are errors.
constexpr double kShortestFrameTime = 1e-6, kLongestFrameTime = 3600.0;
}  // namespace

namespace {

class Parser {
 public:
  Parser(std::string_view text, const std::string& name) : t_(text), name_(name) {}

  // Cold and out of line: the motion loop calls it on every error path.
  [[noreturn]] [[gnu::cold]] [[gnu::noinline]] void fail(std::size_t at, const std::string& expected, const std::string& found) const {
    throw std::runtime_error(name_ + ":" + lineColumn(std::string(t_.substr(0, std::min(at, t_.size()))), at) + ": expected " +
                             expected + ", found " + found);
  }
  std::string describe(std::size_t at) const {
    if (at >= t_.size()) return "the end of the file";
    std::size_t end = at;
    while (end < t_.size() && !std::isspace(static_cast<unsigned char>(t_[end])) && end - at < 24) ++end;
    return "'" + std::string(t_.substr(at, end - at)) + "'";
  }
  void skipSpace() {
    while (p_ < t_.size() && std::isspace(static_cast<unsigned char>(t_[p_]))) ++p_;
  }
  // Skips spaces and tabs but not line ends.
  void skipBlank() {
    while (p_ < t_.size() && (t_[p_] == ' ' || t_[p_] == '\t' || t_[p_] == '\r')) ++p_;
  }
  std::string_view word() {
    skipSpace();
    const std::size_t b = p_;
    while (p_ < t_.size() && !std::isspace(static_cast<unsigned char>(t_[p_]))) ++p_;
    return t_.substr(b, p_ - b);
  }
  std::size_t at() {
    skipSpace();
    return p_;
  }
  bool peekIs(std::string_view w) {
    skipSpace();
    return t_.substr(p_, w.size()) == w &&
           (p_ + w.size() == t_.size() || std::isspace(static_cast<unsigned char>(t_[p_ + w.size()])) || w == "{" || w == "}");
  }
  void expect(std::string_view w) {
    const std::size_t a = at();
    if (t_.substr(p_, w.size()) != w) fail(a, "'" + std::string(w) + "'", describe(a));
    p_ += w.size();
  }
  // The rest of the line (a joint name may hold spaces); stops before a "{" on the same line.
  std::string restOfLine() {
    skipBlank();
    const std::size_t b = p_;
    while (p_ < t_.size() && t_[p_] != '\n' && t_[p_] != '{') ++p_;
    std::size_t e = p_;
    while (e > b && std::isspace(static_cast<unsigned char>(t_[e - 1]))) --e;
    return std::string(t_.substr(b, e - b));
  }
  double number() {
    const std::size_t a = at();
    const char* b = t_.data() + p_;
    const char* end = t_.data() + t_.size();
    if (b < end && *b == '+') ++b;
    double v = 0;
    const auto r = std::from_chars(b, end, v);
    if (r.ec != std::errc() || (r.ptr < end && !std::isspace(static_cast<unsigned char>(*r.ptr)))) fail(a, "a number", describe(a));
    if (!std::isfinite(v)) fail(a, "a finite number", describe(a));
    if (!(std::fabs(v) <= kLargestValue)) fail(a, "a number of at most 1e30", describe(a));
    p_ = static_cast<std::size_t>(r.ptr - t_.data());
    return v;
  }
  int integer() {
    const std::size_t a = at();
    int v = 0;
    const auto r = std::from_chars(t_.data() + p_, t_.data() + t_.size(), v);
    if (r.ec != std::errc()) fail(a, "a whole number", describe(a));
    p_ = static_cast<std::size_t>(r.ptr - t_.data());
    return v;
  }
  bool atEnd() {
    skipSpace();
    return p_ >= t_.size();
  }
  std::size_t position() const { return p_; }
  void seek(std::size_t p) { p_ = p; }
  std::string_view text() const { return t_; }

 private:
  std::string_view t_;
  std::string name_;
  std::size_t p_ = 0;
};

BvhChannel channelOf(Parser& in) {
  const std::size_t a = in.at();
  const std::string_view w = in.word();
  static const std::pair<std::string_view, BvhChannel> names[] = {
      {"Xposition", BvhChannel::kXposition}, {"Yposition", BvhChannel::kYposition}, {"Zposition", BvhChannel::kZposition},
      {"Xrotation", BvhChannel::kXrotation}, {"Yrotation", BvhChannel::kYrotation}, {"Zrotation", BvhChannel::kZrotation}};
  for (const auto& [n, c] : names) {
    if (w == n) return c;
  }
  in.fail(a, "a channel (Xposition ... Zrotation)", in.describe(a));
}

void parseJoint(Parser& in, BvhFile& f, int parent, bool endSite, const std::string& name, int depth) {
  if (depth > 256) in.fail(in.at(), "a hierarchy at most 256 joints deep", "a deeper one");
  BvhJoint j;
  j.name = name;
  j.parent = parent;
  j.end_site = endSite;
  in.expect("{");
  const std::size_t offsetAt = in.at();
  if (!in.peekIs("OFFSET")) in.fail(offsetAt, "OFFSET", in.describe(offsetAt));
  in.word();
  j.offset.x = in.number();
  j.offset.y = in.number();
  j.offset.z = in.number();
  if (!endSite && in.peekIs("CHANNELS")) {
    in.word();
    const std::size_t countAt = in.at();
    const int n = in.integer();
    if (n < 0 || n > 6) in.fail(countAt, "0 to 6 channels", std::to_string(n));
    for (int k = 0; k < n; ++k) {
      const std::size_t channelAt = in.at();
      const BvhChannel c = channelOf(in);
      if (std::find(j.channels.begin(), j.channels.end(), c) != j.channels.end()) {
        in.fail(channelAt, "each channel once in " + name, "a repeated " + std::string(in.text().substr(channelAt, 9)));
      }
      j.channels.push_back(c);
    }
  }
  j.first_value = f.channel_count;
  f.channel_count += static_cast<int>(j.channels.size());
  const int index = static_cast<int>(f.joints.size());
  f.joints.push_back(j);
  while (true) {
    const std::size_t a = in.at();
    if (in.atEnd()) in.fail(a, "'}' closing " + name, "the end of the file");
    if (in.peekIs("}")) {
      in.expect("}");
      return;
    }
    if (endSite) in.fail(a, "'}' closing the End Site", in.describe(a));
    if (in.peekIs("JOINT")) {
      in.word();
      const std::string child = in.restOfLine();
      if (child.empty()) in.fail(in.at(), "a joint name", in.describe(in.at()));
      parseJoint(in, f, index, false, child, depth + 1);
    } else if (in.peekIs("End")) {
      in.word();
      const std::size_t siteAt = in.at();
      if (!in.peekIs("Site")) in.fail(siteAt, "'Site' after 'End'", in.describe(siteAt));
      in.word();
      std::string siteName = in.restOfLine();  // some files name their end sites
      if (siteName.empty()) siteName = name + "_End";
      parseJoint(in, f, index, true, siteName, depth + 1);
    } else {
      in.fail(a, "JOINT, End Site or '}'", in.describe(a));
    }
  }
}

bool blank(char c) { return c == ' ' || c == '\t' || c == '\r'; }

// The common motion value, [-]digits[.digits] with at most 15 significant digits, parsed as an
// integer over a power of ten: both are exact doubles, so the one division rounds correctly
// (Clinger's fast path) and the value equals std::from_chars's. Anything else (exponents,
// long mantissas, inf, nan) returns false and goes to std::from_chars.
bool simpleDecimal(const char*& p, const char* end, double& out) {
  static constexpr double kPowers[] = {1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15};
  const char* q = p;
  const bool negative = q < end && *q == '-';
  if (negative) ++q;
  std::uint64_t mantissa = 0;
  int digits = 0, fraction = 0;
  const char* first = q;
  while (q < end && *q >= '0' && *q <= '9') {
    mantissa = mantissa * 10 + static_cast<unsigned>(*q - '0');
    digits += mantissa != 0;
    ++q;
  }
  const bool integerPart = q > first;
  if (q < end && *q == '.') {
    ++q;
    const char* f0 = q;
    while (q < end && *q >= '0' && *q <= '9') {
      mantissa = mantissa * 10 + static_cast<unsigned>(*q - '0');
      digits += mantissa != 0;
      ++q;
    }
    fraction = static_cast<int>(q - f0);
    if (!integerPart && fraction == 0) return false;
  } else if (!integerPart) {
    return false;
  }
  if (digits > 15 || fraction > 15 || (q < end && !blank(*q) && *q != '\n')) return false;
  const double v = static_cast<double>(mantissa) / kPowers[fraction];
  out = negative ? -v : v;
  p = q;
  return true;
}

// Lines holding anything but blanks in [from, to), `to` at a line start or the end.
int countMotionLines(const char* from, const char* to) {
  int n = 0;
  for (const char* p = from; p < to;) {
    const char* eol = static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(to - p)));
    if (!eol) eol = to;
    const char* q = p;
    while (q < eol && blank(*q)) ++q;
    n += q < eol;
    p = eol + 1;
  }
  return n;
}

// Parses the motion lines in [from, to) (`from` at a line start) into `out`, `channels`
// values each, at most `max_lines` of them; returns how many. The tight loop: this is where
// the bytes are. Throws through in.fail with the line and column of what is wrong.
int parseMotionLines(const Parser& in, const char* from, const char* to, int maxLines, int channels, double* out) {
  const char* const begin = in.text().data();
  int lines = 0;
  for (const char* p = from; p < to;) {
    const char* eol = static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(to - p)));
    if (!eol) eol = to;
    const char* q = p;
    while (q < eol && blank(*q)) ++q;
    if (q < eol) {
      if (lines == maxLines) in.fail(static_cast<std::size_t>(q - begin), std::to_string(maxLines) + " motion lines (Frames:)", "more");
      double* row = out + static_cast<std::size_t>(lines) * channels;
      for (int k = 0; k < channels; ++k) {
        while (q < eol && blank(*q)) ++q;
        if (q >= eol) {
          in.fail(static_cast<std::size_t>(q - begin), std::to_string(channels) + " values on this motion line",
                  std::to_string(k) + " (a truncated frame)");
        }
        const char* start = q;
        if (*q == '+') ++q;
        double v = 0;
        if (simpleDecimal(q, eol, v)) {
          row[k] = v;
          continue;
        }
        const auto r = std::from_chars(q, eol, v);
        if (r.ec != std::errc() || (r.ptr < eol && !blank(*r.ptr))) in.fail(static_cast<std::size_t>(start - begin), "a number", in.describe(static_cast<std::size_t>(start - begin)));
        if (!(std::fabs(v) <= kLargestValue)) {
          in.fail(static_cast<std::size_t>(start - begin), std::isfinite(v) ? "a number of at most 1e30" : "a finite number",
                  in.describe(static_cast<std::size_t>(start - begin)));
        }
        row[k] = v;
        q = r.ptr;
      }
      while (q < eol && blank(*q)) ++q;
      if (q < eol) in.fail(static_cast<std::size_t>(q - begin), std::to_string(channels) + " values on this motion line", "more");
      ++lines;
    }
    p = eol + 1;
  }
  return lines;
}

}  // namespace

BvhFile parseBvh(std::string_view text, const std::string& name) {
  try {
    Parser in(text, name);
    BvhFile f;
    in.expect("HIERARCHY");
    const std::size_t rootAt = in.at();
    if (!in.peekIs("ROOT")) in.fail(rootAt, "ROOT", in.describe(rootAt));
    in.word();
    const std::string root = in.restOfLine();
    if (root.empty()) in.fail(in.at(), "a root name", in.describe(in.at()));
    parseJoint(in, f, -1, false, root, 0);
    const std::size_t motionAt = in.at();
    if (in.peekIs("}")) in.fail(motionAt, "MOTION", "an unbalanced '}'");
    if (in.peekIs("ROOT")) in.fail(motionAt, "MOTION (one ROOT per file)", "a second ROOT");
    in.expect("MOTION");
    in.expect("Frames:");
    const std::size_t framesAt = in.at();
    f.frames = in.integer();
    if (f.frames < 0) in.fail(framesAt, "a frame count >= 0", std::to_string(f.frames));
    in.expect("Frame");
    in.expect("Time:");
    const std::size_t timeAt = in.at();
    f.frame_time = in.number();
    if (!(f.frame_time > 0.0)) in.fail(timeAt, "a Frame Time > 0", in.describe(timeAt));
    if (!(f.frame_time >= kShortestFrameTime && f.frame_time <= kLongestFrameTime)) {
      in.fail(timeAt, "a Frame Time from 1e-6 to 3600 seconds", in.describe(timeAt));
    }
    // Motion lines: one frame per line, channel_count values each. Every value takes two
    // bytes at least, so the storage is sized by the bytes left, never by Frames: alone
    // (Frames: 100000000 in a 160-byte file is a line-count error, not 2 GB).
    const std::string_view t = in.text();
    const char* const begin = t.data();
    const char* const end = begin + t.size();
    const char* body = static_cast<const char*>(std::memchr(begin + in.position(), '\n', static_cast<std::size_t>(end - begin - in.position())));
    body = body ? body + 1 : end;  // past the rest of the Frame Time line
    const std::size_t bytes = static_cast<std::size_t>(end - body);
    const std::size_t most = f.channel_count > 0 ? bytes / (2 * static_cast<std::size_t>(f.channel_count)) + 1 : bytes / 2 + 1;
    // A line holds a frame only in two bytes a value: no more rows than that are allocated,
    // whatever Frames: says (a short file then fails on its line count below).
    f.values.resize(std::min(static_cast<std::size_t>(f.frames), most) * f.channel_count);
    // Long files: two threads, each on half the lines; the first half's lines are counted
    // first so each writes its frames in place.
    const char* mid = end;
    int linesBefore = 0;
    if (bytes > (std::size_t{4} << 20)) {
      const char* nl = static_cast<const char*>(std::memchr(body + bytes / 2, '\n', static_cast<std::size_t>(end - body - bytes / 2)));
      if (nl) {
        mid = nl + 1;
        linesBefore = countMotionLines(body, mid);
        if (linesBefore > f.frames) mid = end;  // too many lines: the one-thread pass says where
      }
    }
    int lines = 0;
    if (mid == end) {
      lines = parseMotionLines(in, body, end, f.frames, f.channel_count, f.values.data());
    } else {
      std::exception_ptr second;
      int secondLines = 0;
      std::thread other([&] {
        try {
          secondLines = parseMotionLines(in, mid, end, f.frames - linesBefore, f.channel_count,
                                         f.values.data() + static_cast<std::size_t>(linesBefore) * f.channel_count);
        } catch (...) {
          second = std::current_exception();
        }
      });
      std::exception_ptr first;
      try {
        lines = parseMotionLines(in, body, mid, linesBefore, f.channel_count, f.values.data());
      } catch (...) {
        first = std::current_exception();
      }
      other.join();
      if (first) std::rethrow_exception(first);  // the earlier error is the one to report
      if (second) std::rethrow_exception(second);
      lines += secondLines;
    }
    f.values.resize(static_cast<std::size_t>(lines) * f.channel_count);
    if (lines != f.frames) in.fail(t.size(), std::to_string(f.frames) + " motion lines (Frames:)", std::to_string(lines));
    return f;
  } catch (const InputError&) {
    throw;
  } catch (const std::runtime_error& e) {  // the parser's errors, and a thread that could not start
    throw InputError(e.what());
  }
}

}  // namespace kine::formats
