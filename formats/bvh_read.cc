// BVH reading: the text parsed into a BvhFile (names, offsets, channels, values), with
// line:column errors; a tight loop for the motion lines, where the bytes are.
#include "formats/bvh.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "formats/detail/json_text.h"

namespace kine::formats {

namespace {

class Parser {
 public:
  Parser(std::string_view text, const std::string& name) : t_(text), name_(name) {}

  // Cold and out of line: the motion loop calls it on every error path.
  [[noreturn]] [[gnu::cold]] [[gnu::noinline]] void fail(std::size_t at, const std::string& expected, const std::string& found) const {
    throw std::runtime_error(name_ + ":" + detail::position(std::string(t_.substr(0, std::min(at, t_.size()))), at) + ": expected " +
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
    for (int k = 0; k < n; ++k) j.channels.push_back(channelOf(in));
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

}  // namespace

BvhParseResult parseBvh(std::string_view text, const std::string& name) {
  BvhParseResult result;
  try {
    Parser in(text, name);
    BvhFile& f = result.file;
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
    // Motion lines: one frame per line, channel_count values each. A tight loop: this is
    // where the bytes are.
    f.values.resize(static_cast<std::size_t>(f.frames) * f.channel_count);
    const std::string_view t = in.text();
    const char* const begin = t.data();
    const char* const end = begin + t.size();
    const char* p = begin + in.position();
    p = static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(end - p)));  // the rest of the Frame Time line
    if (!p) p = end;
    int lines = 0;
    auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
    while (p < end) {
      ++p;  // past '\n'
      const char* eol = static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(end - p)));
      if (!eol) eol = end;
      const char* q = p;
      while (q < eol && blank(*q)) ++q;
      if (q < eol) {
        if (lines == f.frames) in.fail(static_cast<std::size_t>(q - begin), std::to_string(f.frames) + " motion lines (Frames:)", "more");
        double* out = f.values.data() + static_cast<std::size_t>(lines) * f.channel_count;
        for (int k = 0; k < f.channel_count; ++k) {
          while (q < eol && blank(*q)) ++q;
          if (q >= eol) {
            in.fail(static_cast<std::size_t>(q - begin), std::to_string(f.channel_count) + " values on this motion line",
                    std::to_string(k) + " (a truncated frame)");
          }
          const char* start = q;
          if (*q == '+') ++q;
          double v = 0;
          const auto r = std::from_chars(q, eol, v);
          if (r.ec != std::errc() || (r.ptr < eol && !blank(*r.ptr))) in.fail(static_cast<std::size_t>(start - begin), "a number", in.describe(static_cast<std::size_t>(start - begin)));
          if (!std::isfinite(v)) in.fail(static_cast<std::size_t>(start - begin), "a finite number", in.describe(static_cast<std::size_t>(start - begin)));
          out[k] = v;
          q = r.ptr;
        }
        while (q < eol && blank(*q)) ++q;
        if (q < eol) in.fail(static_cast<std::size_t>(q - begin), std::to_string(f.channel_count) + " values on this motion line", "more");
        ++lines;
      }
      p = eol;
    }
    f.values.resize(static_cast<std::size_t>(lines) * f.channel_count);
    if (lines != f.frames) in.fail(t.size(), std::to_string(f.frames) + " motion lines (Frames:)", std::to_string(lines));
    result.ok = true;
  } catch (const std::runtime_error& e) {
    result.ok = false;
    result.error = e.what();
    result.file = {};
  }
  return result;
}

}  // namespace kine::formats
