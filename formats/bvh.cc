#include "formats/bvh.h"

#include <charconv>
#include <cmath>
#include <map>
#include <numbers>
#include <stdexcept>
#include <unordered_set>

#include <glm/gtc/quaternion.hpp>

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

glm::dvec3 axisOf(char c) { return c == 'X' ? glm::dvec3(1, 0, 0) : c == 'Y' ? glm::dvec3(0, 1, 0) : glm::dvec3(0, 0, 1); }

void appendNumber(std::string& out, double v) {
  if (std::fabs(v) < 5e-7) v = 0.0;  // no "-0.000000"
  char buf[48];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, 6);
  out.append(buf, r.ptr);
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
  validateClip(s, clip);
  const std::string& order = o.rotation_order;
  const bool validOrder = order.size() == 3 && order.find('X') != std::string::npos && order.find('Y') != std::string::npos &&
                          order.find('Z') != std::string::npos;
  if (!validOrder) throw std::invalid_argument("rotation order: expected one of XYZ, XZY, YXZ, YZX, ZXY, ZYX, got '" + order + "'");
  const std::vector<OutJoint> joints = planJoints(s, o.names);
  const double scale = o.units == BvhUnits::kCentimetres ? 100.0 : 1.0;
  const glm::dvec3 u0 = axisOf(order[0]), u1 = axisOf(order[1]), u2 = axisOf(order[2]);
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
  std::vector<glm::dvec3> previous(joints.size(), glm::dvec3(0.0));
  Pose pose(s);
  const bool identity = o.names == BvhNames::kBiped;
  for (int f = 0; f < frames; ++f) {
    if (!identity) poseAtFrame(s, clip, f, pose);
    const glm::vec3 rootPos = identity ? clip.root_translation[f] : pose.world[joints[0].source].translation;
    appendNumber(out, rootPos.x * scale);
    out += ' ';
    appendNumber(out, rootPos.y * scale);
    out += ' ';
    appendNumber(out, rootPos.z * scale);
    for (std::size_t k = 0; k < joints.size(); ++k) {
      const OutJoint& j = joints[k];
      if (j.end_site) continue;
      glm::dquat q;
      if (identity) {
        const glm::quat& l = clip.rotation(f, j.source);
        q = glm::dquat(l.w, l.x, l.y, l.z);
      } else {
        const glm::quat w = j.parent < 0 ? pose.world[j.source].rotation
                                         : glm::inverse(pose.world[joints[j.parent].source].rotation) * pose.world[j.source].rotation;
        q = glm::dquat(w.w, w.x, w.y, w.z);
      }
      const EulerAngles e = decomposeRotation(glm::mat3_cast(glm::normalize(q)), u0, u1, u2);
      // The branch nearer the previous frame, each angle unwrapped next to its previous value,
      // so curves in the reader's editor stay continuous.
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
      for (int i = 0; i < 3; ++i) {
        out += ' ';
        appendNumber(out, a[i] * 180.0 / std::numbers::pi);
      }
    }
    out += '\n';
  }
  return out;
}

// ---------- reading ----------

namespace {

class Parser {
 public:
  Parser(std::string_view text, const std::string& name) : t_(text), name_(name) {}

  [[noreturn]] void fail(std::size_t at, const std::string& expected, const std::string& found) const {
    int line = 1, column = 1;
    for (std::size_t i = 0; i < at && i < t_.size(); ++i) {
      if (t_[i] == '\n') {
        ++line;
        column = 1;
      } else {
        ++column;
      }
    }
    throw std::runtime_error(name_ + ":" + std::to_string(line) + ":" + std::to_string(column) + ": expected " + expected +
                             ", found " + found);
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
    // Motion lines: one frame per line, channel_count values each.
    f.values.reserve(static_cast<std::size_t>(f.frames) * f.channel_count);
    const std::string_view t = in.text();
    std::size_t p = in.position();
    while (p < t.size() && t[p] != '\n') ++p;  // the rest of the Frame Time line
    int lines = 0;
    while (p < t.size()) {
      ++p;  // past '\n'
      std::size_t e = p;
      while (e < t.size() && t[e] != '\n') ++e;
      std::size_t q = p;
      while (q < e && std::isspace(static_cast<unsigned char>(t[q]))) ++q;
      if (q < e) {
        if (lines == f.frames) in.fail(q, std::to_string(f.frames) + " motion lines (Frames:)", "more");
        in.seek(q);
        for (int k = 0; k < f.channel_count; ++k) {
          in.skipBlank();
          if (in.position() >= e) {
            in.fail(in.position(), std::to_string(f.channel_count) + " values on this motion line", std::to_string(k) + " (a truncated frame)");
          }
          f.values.push_back(in.number());
        }
        in.skipBlank();
        if (in.position() < e) in.fail(in.position(), std::to_string(f.channel_count) + " values on this motion line", "more");
        ++lines;
      }
      p = e;
    }
    if (lines != f.frames) in.fail(t.size(), std::to_string(f.frames) + " motion lines (Frames:)", std::to_string(lines));
    result.ok = true;
  } catch (const std::runtime_error& e) {
    result.ok = false;
    result.error = e.what();
    result.file = {};
  }
  return result;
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
  for (int fr = 0; fr < f.frames; ++fr) {
    const double* v = f.values.data() + static_cast<std::size_t>(fr) * f.channel_count;
    for (std::size_t ji = 0; ji < f.joints.size(); ++ji) {
      const BvhJoint& j = f.joints[ji];
      glm::dquat q(1, 0, 0, 0);
      // Position channels replace the OFFSET component they name (Blender, Assimp), or add to
      // it (three.js) when asked.
      glm::dvec3 pos = j.offset;
      for (std::size_t c = 0; c < j.channels.size(); ++c) {
        const double value = v[j.first_value + c];
        const int ch = static_cast<int>(j.channels[c]);
        if (ch < 3) {
          pos[ch] = o.positions_add_to_offset ? pos[ch] + value : value;
        } else {
          glm::dvec3 axis(0.0);
          axis[ch - 3] = 1.0;
          q = q * glm::angleAxis(value * std::numbers::pi / 180.0, axis);
        }
      }
      a.clip.rotation(fr, static_cast<int>(ji)) = glm::quat(static_cast<float>(q.w), static_cast<float>(q.x),
                                                            static_cast<float>(q.y), static_cast<float>(q.z));
      if (j.parent < 0) a.clip.root_translation[fr] = glm::vec3(pos * o.metres_per_unit);
    }
  }
  return a;
}

}  // namespace kine::formats
