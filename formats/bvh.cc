#include "formats/bvh.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cstring>
#include <functional>
#include <memory>
#include <ostream>
#include <sstream>
#include <thread>
#include <cmath>
#include <map>
#include <numbers>
#include <stdexcept>
#include <unordered_set>

#include <glm/gtc/quaternion.hpp>

#include "formats/detail/json_text.h"
#include "kine/rotation.h"

namespace kine::formats {

namespace {

// ---------- writing ----------

struct OutJoint {
  std::string name;
  int source = -1;    // skeleton joint whose world transform this joint follows
  int parent = -1;    // index into the output list
  bool end_site = false;
  glm::dvec3 offset{0.0};  // metres, in the parent's rest frame
};

std::string underscored(std::string s) {
  for (char& c : s) {
    if (c == ' ') c = '_';
  }
  return s;
}

std::vector<int> depthFirst(const Skeleton& s) {
  std::vector<int> order, stack{0};
  while (!stack.empty()) {
    const int j = stack.back();
    stack.pop_back();
    order.push_back(j);
    const std::vector<int> kids = s.children(j);
    for (auto it = kids.rbegin(); it != kids.rend(); ++it) stack.push_back(*it);
  }
  return order;
}

// Character Studio's word for a Biped joint (the part after the root name), or "".
std::string csName(const std::string& part) {
  static const std::map<std::string, std::string> words = {
      {"Pelvis", "Hips"},          {"Spine", "Chest"},          {"Spine1", "Chest2"},       {"Spine2", "Chest3"},
      {"Spine3", "Chest4"},        {"Neck", "Neck"},            {"Neck1", "Neck2"},         {"Neck2", "Neck3"},
      {"Neck3", "Neck4"},          {"Head", "Head"},            {"L Clavicle", "LeftCollar"}, {"L UpperArm", "LeftShoulder"},
      {"L Forearm", "LeftElbow"},  {"L Hand", "LeftWrist"},     {"R Clavicle", "RightCollar"}, {"R UpperArm", "RightShoulder"},
      {"R Forearm", "RightElbow"}, {"R Hand", "RightWrist"},    {"L Thigh", "LeftHip"},     {"L Calf", "LeftKnee"},
      {"L Foot", "LeftAnkle"},     {"L Toe0", "LeftToe"},       {"R Thigh", "RightHip"},    {"R Calf", "RightKnee"},
      {"R Foot", "RightAnkle"},    {"R Toe0", "RightToe"}};
  const auto it = words.find(part);
  return it == words.end() ? "" : it->second;
}

std::vector<OutJoint> planJoints(const Skeleton& s, BvhNames names) {
  std::vector<OutJoint> out;
  const Pose rest(s);
  const std::vector<int> order = depthFirst(s);
  auto restLocal = [&](int parentSource, int source) {
    const Transform& p = rest.world[parentSource];
    return glm::dvec3(glm::inverse(p.rotation) * (rest.world[source].translation - p.translation));
  };
  if (names == BvhNames::kBiped) {
    std::vector<int> index(s.jointCount(), -1);
    for (int j : order) {
      OutJoint o;
      o.source = j;
      o.parent = s.parent(j) < 0 ? -1 : index[s.parent(j)];
      o.end_site = j != 0 && s.children(j).empty();
      o.name = underscored(s.name(j));
      o.offset = j == 0 ? glm::dvec3(0.0) : glm::dvec3(s.restOffset(j));
      index[j] = static_cast<int>(out.size());
      out.push_back(o);
    }
    return out;
  }
  // cs: keep the joints Character Studio has words for, each under its nearest kept ancestor.
  const std::string root = s.name(0) + " ";
  std::vector<int> kept(s.jointCount(), -1);
  for (int j : order) {
    const std::string& n = s.name(j);
    if (n.rfind(root, 0) != 0) continue;
    const std::string word = csName(n.substr(root.size()));
    if (word.empty()) continue;
    int ancestor = s.parent(j);
    while (ancestor >= 0 && kept[ancestor] < 0) ancestor = s.parent(ancestor);
    OutJoint o;
    o.name = word;
    o.source = j;
    o.parent = ancestor < 0 ? -1 : kept[ancestor];
    if (o.parent < 0 && !out.empty()) throw std::invalid_argument("BVH cs names: expected one root (Hips), found two");
    o.offset = o.parent < 0 ? glm::dvec3(0.0) : restLocal(out[o.parent].source, j);
    kept[j] = static_cast<int>(out.size());
    out.push_back(o);
  }
  if (out.empty() || out[0].name != "Hips") {
    throw std::invalid_argument("BVH cs names: expected a Biped skeleton (" + s.name(0) + " Pelvis, ...), found none of its joints");
  }
  // Leaves get an End Site toward the first leaf of the source's subtree (head top, fingertip, toe tip).
  const std::size_t n = out.size();
  for (std::size_t k = 0; k < n; ++k) {
    bool hasChild = false;
    for (std::size_t m = 0; m < n; ++m) hasChild = hasChild || out[m].parent == static_cast<int>(k);
    if (hasChild) continue;
    int leaf = out[k].source;
    while (!s.children(leaf).empty()) leaf = s.children(leaf).front();
    if (leaf == out[k].source) continue;
    OutJoint e;
    e.name = out[k].name + "_End";
    e.source = leaf;
    e.parent = static_cast<int>(k);
    e.end_site = true;
    e.offset = restLocal(out[k].source, leaf);
    out.push_back(e);
  }
  // Keep parent-before-child depth-first order for writing: rebuild it.
  std::vector<OutJoint> sorted;
  std::vector<int> remap(out.size(), -1);
  std::vector<int> stack{0};
  while (!stack.empty()) {
    const int k = stack.back();
    stack.pop_back();
    remap[k] = static_cast<int>(sorted.size());
    sorted.push_back(out[k]);
    for (int m = static_cast<int>(out.size()) - 1; m >= 0; --m) {
      if (out[m].parent == k) stack.push_back(m);
    }
  }
  for (OutJoint& o : sorted) o.parent = o.parent < 0 ? -1 : remap[o.parent];
  return sorted;
}

// Euler angles for a BVH channel order (axes are basis vectors), in float: what the writer
// needs at every joint of every frame, and float keeps it cheap while staying within 1e-6 rad.
// Same method as kine::decomposeRotation: R' = P^T R P is an X-Y-Z product.
struct FloatEuler {
  int index[3];
  float sign[3];
  float det;
};

FloatEuler floatEuler(const std::string& order) {
  FloatEuler e{};
  for (int i = 0; i < 3; ++i) {
    e.index[i] = order[i] - 'X';
    e.sign[i] = 1.0f;
  }
  // det of the permutation matrix: +1 for even permutations (XYZ, YZX, ZXY).
  const bool even = (e.index[0] + 1) % 3 == e.index[1];
  e.det = even ? 1.0f : -1.0f;
  return e;
}

// atan2 to about 1e-8 rad, several times cheaper than libm's: octant reduction to [0, 1],
// then atan(x) = pi/6 + atan((x - 1/sqrt 3) / (1 + x/sqrt 3)) above tan(pi/12), and five
// terms of the series on |t| <= tan(pi/12) (remainder below t^11 / 11 = 5e-8).
double fastAtan2(double y, double x) {
  const double ax = std::fabs(x), ay = std::fabs(y);
  if (ax == 0.0 && ay == 0.0) return 0.0;
  const bool swap = ay > ax;
  double t = swap ? ax / ay : ay / ax;  // in [0, 1]
  double base = 0.0;
  constexpr double kTan15 = 0.26794919243112270, kInvSqrt3 = 0.57735026918962576;
  if (t > kTan15) {
    t = (t - kInvSqrt3) / (1.0 + t * kInvSqrt3);
    base = std::numbers::pi / 6.0;
  }
  const double t2 = t * t;
  double a = base + t * (1.0 + t2 * (-1.0 / 3 + t2 * (1.0 / 5 + t2 * (-1.0 / 7 + t2 * (1.0 / 9 + t2 * (-1.0 / 11))))));
  if (swap) a = std::numbers::pi / 2 - a;
  if (x < 0) a = std::numbers::pi - a;
  return y < 0 ? -a : a;
}

void eulerOf(const FloatEuler& e, const glm::quat& q, float (&first)[3], float (&second)[3]) {
  const glm::mat3 R = glm::mat3_cast(q);
  auto r = [&](int i, int j) { return static_cast<double>(R[e.index[j]][e.index[i]]); };  // (P^T R P)(i, j)
  const double h = std::sqrt(r(1, 2) * r(1, 2) + r(2, 2) * r(2, 2));
  // At gimbal lock h vanishes: a = 0 and c carries the whole rotation.
  const double a = h > 1e-7 ? fastAtan2(-r(1, 2), r(2, 2)) : 0.0;
  const double b = fastAtan2(std::clamp(r(0, 2), -1.0, 1.0), std::sqrt(r(0, 0) * r(0, 0) + r(0, 1) * r(0, 1)));
  const double ca = h > 1e-7 ? r(2, 2) / h : 1.0, sa = h > 1e-7 ? -r(1, 2) / h : 0.0;
  const double c = fastAtan2(ca * r(1, 0) + sa * r(2, 0), ca * r(1, 1) + sa * r(2, 1));
  const double pi = std::numbers::pi;
  first[0] = static_cast<float>(e.det * a);
  first[1] = static_cast<float>(e.det * b);
  first[2] = static_cast<float>(e.det * c);
  second[0] = static_cast<float>(e.det * (a > 0 ? a - pi : a + pi));
  second[1] = static_cast<float>(e.det * (b > 0 ? pi - b : -pi - b));
  second[2] = static_cast<float>(e.det * (c > 0 ? c - pi : c + pi));
}


// %.6f, written by hand into `p` (at least 32 bytes free); returns the end. std::to_chars
// (fixed, 6) costs about 100 ns a number, and a BVH is nothing but numbers. Rounds v * 1e6 to
// the nearest integer (the last digit can differ from printf's in exact halfway cases, below
// the file's precision anyway).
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

}  // namespace

BvhNames parseBvhNames(std::string_view n) {
  if (n == "biped") return BvhNames::kBiped;
  if (n == "cs") return BvhNames::kCharacterStudio;
  throw std::invalid_argument("--names: expected biped or cs, got '" + std::string(n) + "'");
}

BvhUnits parseBvhUnits(std::string_view n) {
  if (n == "cm") return BvhUnits::kCentimetres;
  if (n == "m") return BvhUnits::kMetres;
  throw std::invalid_argument("--units: expected cm or m, got '" + std::string(n) + "'");
}

std::string writeBvh(const Skeleton& s, const MotionClip& clip, const BvhWriteOptions& o) {
  std::ostringstream text;
  writeBvh(text, s, clip, o);
  return std::move(text).str();
}

void writeBvh(std::ostream& sink, const Skeleton& s, const MotionClip& clip, const BvhWriteOptions& o) {
  validateClip(s, clip);
  const std::string& order = o.rotation_order;
  const bool validOrder = order.size() == 3 && order.find('X') != std::string::npos && order.find('Y') != std::string::npos &&
                          order.find('Z') != std::string::npos;
  if (!validOrder) throw std::invalid_argument("rotation order: expected one of XYZ, XZY, YXZ, YZX, ZXY, ZYX, got '" + order + "'");
  const std::vector<OutJoint> joints = planJoints(s, o.names);
  const double scale = o.units == BvhUnits::kCentimetres ? 100.0 : 1.0;
  const FloatEuler euler = floatEuler(order);
  const std::string rotationChannels = std::string(1, order[0]) + "rotation " + order[1] + "rotation " + order[2] + "rotation";

  std::string out = "HIERARCHY\n";
  std::vector<int> depth(joints.size(), 0);
  auto indent = [&](int d) { out.append(static_cast<std::size_t>(d), '\t'); };
  auto closeTo = [&](int fromDepth, int toDepth) {
    for (int d = fromDepth; d > toDepth; --d) {
      indent(d - 1);
      out += "}\n";
    }
  };
  int open = 0;  // braces open
  for (std::size_t k = 0; k < joints.size(); ++k) {
    const OutJoint& j = joints[k];
    depth[k] = j.parent < 0 ? 0 : depth[j.parent] + 1;
    closeTo(open, depth[k]);
    open = depth[k];
    indent(depth[k]);
    if (j.parent < 0) out += "ROOT " + j.name + "\n";
    else if (j.end_site) out += "End Site\n";
    else out += "JOINT " + j.name + "\n";
    indent(depth[k]);
    out += "{\n";
    ++open;
    indent(depth[k] + 1);
    out += "OFFSET ";
    appendNumber(out, j.offset.x * scale);
    out += ' ';
    appendNumber(out, j.offset.y * scale);
    out += ' ';
    appendNumber(out, j.offset.z * scale);
    out += '\n';
    if (!j.end_site) {
      indent(depth[k] + 1);
      out += j.parent < 0 ? "CHANNELS 6 Xposition Yposition Zposition " + rotationChannels + "\n"
                          : "CHANNELS 3 " + rotationChannels + "\n";
    }
  }
  closeTo(open, 0);

  const int frames = clip.frameCount();
  out += "MOTION\nFrames: " + std::to_string(frames) + "\nFrame Time: ";
  {
    char buf[48];
    const auto r = std::to_chars(buf, buf + sizeof buf, static_cast<double>(clip.frame_time), std::chars_format::fixed, 7);
    out.append(buf, r.ptr);
    out += '\n';
  }
  const bool identity = o.names == BvhNames::kBiped;
  std::vector<int> rotated;  // output joints with rotation channels
  for (std::size_t k = 0; k < joints.size(); ++k) {
    if (!joints[k].end_site) rotated.push_back(static_cast<int>(k));
  }
  const int nr = static_cast<int>(rotated.size());
  // Frames go in blocks: (A) both Euler branches of every joint, in parallel; (B) the branch
  // nearer the previous frame and each angle unwrapped next to its previous value, in order,
  // so curves stay continuous in the reader's editor; (C) the text, in parallel. A and C are
  // nearly all the work and split over two threads for long clips; the bytes do not depend
  // on the split.
  constexpr int kBlock = 2048;
  std::vector<float> branches(static_cast<std::size_t>(std::min(frames, kBlock)) * nr * 6);
  std::vector<double> chosen(static_cast<std::size_t>(std::min(frames, kBlock)) * nr * 3);
  std::vector<glm::dvec3> previous(nr, glm::dvec3(0.0));
  std::vector<glm::vec3> roots(std::min(frames, kBlock));
  Pose pose(s);
  const std::size_t frameBytes = static_cast<std::size_t>(3 + 3 * nr) * 40 + 2;
  // Each thread's text for a block goes to a buffer of its own, allocated once and never
  // zero-filled (a std::string resize would clear it every block).
  const std::size_t partBytes = frameBytes * static_cast<std::size_t>(std::min(frames, kBlock));
  std::unique_ptr<char[]> parts[2] = {std::unique_ptr<char[]>(new char[partBytes]), std::unique_ptr<char[]>(new char[partBytes])};
  std::size_t partLength[2] = {0, 0};
  // The hierarchy, then the motion block by block: the whole file is never held in memory.
  sink.write(out.data(), static_cast<std::streamsize>(out.size()));
  auto runSplit = [&](int count, const std::function<void(int, int, int)>& work) {
    if (count < 256) {
      work(0, 0, count);
      return;
    }
    const int half = count / 2;
    std::thread other([&] { work(1, half, count); });
    work(0, 0, half);
    other.join();
  };
  for (int b0 = 0; b0 < frames; b0 += kBlock) {
    const int bn = std::min(kBlock, frames - b0);
    // A.
    if (identity) {
      runSplit(bn, [&](int, int lo, int hi) {
        for (int i = lo; i < hi; ++i) {
          for (int r = 0; r < nr; ++r) {
            float* e = &branches[(static_cast<std::size_t>(i) * nr + r) * 6];
            float e1[3], e2[3];
            eulerOf(euler, glm::normalize(clip.rotation(b0 + i, joints[rotated[r]].source)), e1, e2);
            std::copy(e1, e1 + 3, e);
            std::copy(e2, e2 + 3, e + 3);
          }
          roots[i] = clip.root_translation[b0 + i];
        }
      });
    } else {
      for (int i = 0; i < bn; ++i) {
        poseAtFrame(s, clip, b0 + i, pose);
        for (int r = 0; r < nr; ++r) {
          const OutJoint& j = joints[rotated[r]];
          const glm::quat q = glm::normalize(j.parent < 0 ? pose.world[j.source].rotation
                                                          : glm::inverse(pose.world[joints[j.parent].source].rotation) *
                                                                pose.world[j.source].rotation);
          float* e = &branches[(static_cast<std::size_t>(i) * nr + r) * 6];
          float e1[3], e2[3];
          eulerOf(euler, q, e1, e2);
          std::copy(e1, e1 + 3, e);
          std::copy(e2, e2 + 3, e + 3);
        }
        roots[i] = pose.world[joints[0].source].translation;
      }
    }
    // B.
    auto wrap = [](double d) {
      while (d > std::numbers::pi) d -= 2.0 * std::numbers::pi;
      while (d <= -std::numbers::pi) d += 2.0 * std::numbers::pi;
      return d;
    };
    for (int i = 0; i < bn; ++i) {
      const int f = b0 + i;
      for (int r = 0; r < nr; ++r) {
        const float* e = &branches[(static_cast<std::size_t>(i) * nr + r) * 6];
        glm::dvec3& prev = previous[r];
        double d1 = 0, d2 = 0;
        for (int c = 0; c < 3; ++c) {
          d1 += std::fabs(wrap(e[c] - prev[c]));
          d2 += std::fabs(wrap(e[3 + c] - prev[c]));
        }
        const float* pick = f > 0 && d2 < d1 ? e + 3 : e;
        glm::dvec3 a(pick[0], pick[1], pick[2]);
        if (f > 0) {
          for (int c = 0; c < 3; ++c) a[c] = prev[c] + wrap(a[c] - prev[c]);
        }
        prev = a;
        double* dst = &chosen[(static_cast<std::size_t>(i) * nr + r) * 3];
        dst[0] = a[0];
        dst[1] = a[1];
        dst[2] = a[2];
      }
    }
    // C. Numbers straight into each part's storage: at most 40 bytes a value.
    runSplit(bn, [&](int t, int lo, int hi) {
      char* const begin = parts[t].get();
      char* p = begin;
      for (int i = lo; i < hi; ++i) {
        p = writeNumber(p, roots[i].x * scale);
        *p++ = ' ';
        p = writeNumber(p, roots[i].y * scale);
        *p++ = ' ';
        p = writeNumber(p, roots[i].z * scale);
        const double* a = &chosen[static_cast<std::size_t>(i) * nr * 3];
        for (int c = 0; c < 3 * nr; ++c) {
          *p++ = ' ';
          p = writeNumber(p, a[c] * (180.0 / std::numbers::pi));
        }
        *p++ = '\n';
      }
      partLength[t] = static_cast<std::size_t>(p - begin);
    });
    sink.write(parts[0].get(), static_cast<std::streamsize>(partLength[0]));
    if (bn >= 256) sink.write(parts[1].get(), static_cast<std::streamsize>(partLength[1]));
  }
  if (!sink) throw std::runtime_error("BVH: writing the motion failed");
}

// ---------- reading ----------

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

std::string writeBvhLike(const BvhFile& shape, double mpu, const Skeleton& s, const MotionClip& clip) {
  validateClip(s, clip);
  if (static_cast<int>(shape.joints.size()) != s.jointCount() || !(mpu > 0)) {
    throw std::invalid_argument("BVH: expected the skeleton read from the shape file, and a positive unit");
  }
  std::string out = "HIERARCHY\n";
  std::vector<int> depth(shape.joints.size(), 0);
  int open = 0;
  auto indent = [&](int d) { out.append(static_cast<std::size_t>(d), '\t'); };
  static const char* channelNames[] = {"Xposition", "Yposition", "Zposition", "Xrotation", "Yrotation", "Zrotation"};
  for (std::size_t k = 0; k < shape.joints.size(); ++k) {
    const BvhJoint& j = shape.joints[k];
    depth[k] = j.parent < 0 ? 0 : depth[j.parent] + 1;
    for (int d = open; d > depth[k]; --d) {
      indent(d - 1);
      out += "}\n";
    }
    indent(depth[k]);
    out += j.parent < 0 ? "ROOT " + j.name + "\n" : j.end_site ? "End Site\n" : "JOINT " + j.name + "\n";
    indent(depth[k]);
    out += "{\n";
    open = depth[k] + 1;
    indent(depth[k] + 1);
    out += "OFFSET ";
    appendNumber(out, j.offset.x);
    out += ' ';
    appendNumber(out, j.offset.y);
    out += ' ';
    appendNumber(out, j.offset.z);
    out += '\n';
    if (!j.end_site) {
      indent(depth[k] + 1);
      out += "CHANNELS " + std::to_string(j.channels.size());
      for (BvhChannel c : j.channels) out += std::string(" ") + channelNames[static_cast<int>(c)];
      out += '\n';
    }
  }
  for (int d = open; d > 0; --d) {
    indent(d - 1);
    out += "}\n";
  }
  out += "MOTION\nFrames: " + std::to_string(clip.frameCount()) + "\nFrame Time: ";
  appendNumber(out, clip.frame_time);
  out += '\n';
  // Per joint: its rotation channels' axes, completed to three for the decomposition.
  std::vector<std::array<glm::dvec3, 3>> axes(shape.joints.size());
  for (std::size_t k = 0; k < shape.joints.size(); ++k) {
    int n = 0;
    bool used[3] = {false, false, false};
    for (BvhChannel c : shape.joints[k].channels) {
      const int ch = static_cast<int>(c);
      if (ch >= 3 && n < 3) {
        axes[k][n] = glm::dvec3(0.0);
        axes[k][n][ch - 3] = 1.0;
        used[ch - 3] = true;
        ++n;
      }
    }
    for (int a = 0; a < 3 && n < 3; ++a) {
      if (used[a]) continue;
      axes[k][n] = glm::dvec3(0.0);
      axes[k][n][a] = 1.0;
      ++n;
    }
  }
  std::vector<glm::dvec3> previous(shape.joints.size(), glm::dvec3(0.0));
  for (int f = 0; f < clip.frameCount(); ++f) {
    bool first = true;
    for (std::size_t k = 0; k < shape.joints.size(); ++k) {
      const BvhJoint& j = shape.joints[k];
      if (j.channels.empty()) continue;
      const glm::quat& l = clip.rotation(f, static_cast<int>(k));
      const EulerAngles e = decomposeRotation(glm::mat3_cast(glm::normalize(glm::dquat(l.w, l.x, l.y, l.z))), axes[k][0], axes[k][1], axes[k][2]);
      auto distance = [&](const glm::dvec3& a) {
        double d = 0;
        for (int i = 0; i < 3; ++i) d += std::fabs(wrapAngle(a[i] - previous[k][i]));
        return d;
      };
      glm::dvec3 a = f > 0 && distance(e.second) < distance(e.first) ? e.second : e.first;
      if (f > 0) {
        for (int i = 0; i < 3; ++i) a[i] = previous[k][i] + wrapAngle(a[i] - previous[k][i]);
      }
      previous[k] = a;
      int rotation = 0;
      for (BvhChannel c : j.channels) {
        const int ch = static_cast<int>(c);
        double v;
        if (ch < 3) {
          v = j.parent < 0 ? clip.root_translation[f][ch] / mpu : j.offset[ch];
        } else {
          v = a[rotation++] * 180.0 / std::numbers::pi;
        }
        if (!first) out += ' ';
        first = false;
        appendNumber(out, v);
      }
    }
    out += '\n';
  }
  return out;
}

BvhAnimation toAnimation(const BvhFile& f, const BvhReadOptions& o) {
  if (f.joints.empty()) throw std::invalid_argument("BVH: expected at least one joint");
  RawSkeleton raw;
  std::unordered_set<std::string> names;
  for (const BvhJoint& j : f.joints) {
    RawJoint r;
    r.name = j.name;
    for (int k = 2; !names.insert(r.name).second; ++k) r.name = j.name + "_" + std::to_string(k);
    r.parent = j.parent;
    r.offset = glm::vec3(j.offset * o.metres_per_unit);
    // A non-root joint with position channels: its first frame gives the offset (a clip holds
    // rotations only below the root).
    if (j.parent >= 0 && f.frames > 0) {
      for (std::size_t c = 0; c < j.channels.size(); ++c) {
        const int axis = static_cast<int>(j.channels[c]);
        if (axis < 3) {
          const double v = f.values[j.first_value + c] * o.metres_per_unit;
          r.offset[axis] = static_cast<float>(o.positions_add_to_offset ? r.offset[axis] + v : v);
        }
      }
    }
    raw.joints.push_back(r);
  }
  BvhAnimation a{buildSkeleton(raw), {}};
  const int frames = std::max(f.frames, 1);
  a.clip = makeRestClip(a.skeleton, frames, static_cast<float>(f.frame_time > 0 ? f.frame_time : 1.0 / 30.0), 0);
  // Frames are independent: two threads take half each for long files.
  auto convert = [&](int begin, int end) {
    for (int fr = begin; fr < end; ++fr) {
      const double* v = f.values.data() + static_cast<std::size_t>(fr) * f.channel_count;
      for (std::size_t ji = 0; ji < f.joints.size(); ++ji) {
        const BvhJoint& j = f.joints[ji];
        glm::quat q(1, 0, 0, 0);
        // Position channels replace the OFFSET component they name (Blender, Assimp), or add to
        // it (three.js) when asked.
        glm::dvec3 pos = j.offset;
        for (std::size_t c = 0; c < j.channels.size(); ++c) {
          const double value = v[j.first_value + c];
          const int ch = static_cast<int>(j.channels[c]);
          if (ch < 3) {
            pos[ch] = o.positions_add_to_offset ? pos[ch] + value : value;
          } else {
            // A rotation about one axis: cos and sin of the half angle in the axis's slot.
            const float half = static_cast<float>(value * (std::numbers::pi / 360.0));
            glm::quat r(std::cos(half), 0.0f, 0.0f, 0.0f);
            r[ch - 3] = std::sin(half);  // glm::quat indexes x, y, z, w
            q = q * r;
          }
        }
        a.clip.rotation(fr, static_cast<int>(ji)) = q;
        if (j.parent < 0) a.clip.root_translation[fr] = glm::vec3(pos * o.metres_per_unit);
      }
    }
  };
  if (f.frames >= 512) {
    const int half = f.frames / 2;
    std::thread other(convert, half, f.frames);
    convert(0, half);
    other.join();
  } else {
    convert(0, f.frames);
  }
  return a;
}

}  // namespace kine::formats
