// BVH writing: our skeleton's motion in the shape real readers need (DESIGN.md section 6),
// and a motion written back in the shape of an existing file (writeBvhLike).
#include "formats/bvh.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <memory>
#include <numbers>
#include <set>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include <glm/gtc/quaternion.hpp>

#include "formats/detail/number_text.h"
#include "formats/detail/two_threads.h"
#include "kine/rig/biped_names.h"
#include "kine/rotation.h"

namespace kine::formats {

using detail::appendNumber;
using detail::writeNumber;

namespace {

// ---------- writing ----------

struct OutJoint {
  std::string name;
  int source = -1;    // skeleton joint whose world transform this joint follows
  int parent = -1;    // index into the output list
  bool end_site = false;
  glm::dvec3 offset{0.0};  // metres, in the parent's rest frame
};

// A joint name as a BVH line can hold it: every reader splits "JOINT name" on whitespace and
// counts braces, so whitespace, control bytes, '{' and '}' become '_' (Bip01 L UpperArm is
// written Bip01_L_UpperArm), and an empty name becomes "joint".
std::string bvhWord(const std::string& name) {
  std::string s = name.empty() ? std::string("joint") : name;
  for (char& c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (u <= 0x20 || u == 0x7f || c == '{' || c == '}') c = '_';
  }
  return s;
}

}  // namespace

std::vector<std::string> bvhJointNames(const std::vector<std::string>& names) {
  std::vector<std::string> out;
  out.reserve(names.size());
  std::set<std::string> taken;
  for (const std::string& n : names) taken.insert(bvhWord(n));
  std::set<std::string> used;
  for (const std::string& n : names) {
    std::string word = bvhWord(n);
    // Two names that are one after the change (or were one before it): the later ones get
    // "_2", "_3", ..., a suffix no other name has.
    if (used.count(word)) {
      for (int k = 2;; ++k) {
        const std::string candidate = word + "_" + std::to_string(k);
        if (!used.count(candidate) && !taken.count(candidate)) {
          word = candidate;
          break;
        }
      }
    }
    used.insert(word);
    out.push_back(word);
  }
  return out;
}

namespace {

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
  const BipedPart* p = findBipedPart(part);
  return p ? std::string(p->cs_word) : std::string();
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
    std::vector<std::string> source;
    for (int j = 0; j < s.jointCount(); ++j) source.push_back(s.name(j));
    const std::vector<std::string> words = bvhJointNames(source);
    std::vector<int> index(s.jointCount(), -1);
    for (int j : order) {
      OutJoint o;
      o.source = j;
      o.parent = s.parent(j) < 0 ? -1 : index[s.parent(j)];
      o.end_site = j != 0 && s.children(j).empty();
      o.name = words[j];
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
  // std::ostringstream swallows std::bad_alloc and stops growing: never a truncated file.
  if (text.fail()) throw std::runtime_error("BVH: out of memory while writing the motion (" + std::to_string(clip.frameCount()) + " frames)");
  return std::move(text).str();
}

namespace {

// The HIERARCHY section and the MOTION header: each joint's OFFSET (scaled to the output
// units) and CHANNELS, six on the joints `moves` says carry positions.
template <class Moves>
std::string hierarchyText(const std::vector<OutJoint>& joints, const Moves& moves, double scale, const std::string& rotationChannels,
                          const MotionClip& clip) {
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
      out += moves(j) ? "CHANNELS 6 Xposition Yposition Zposition " + rotationChannels + "\n" : "CHANNELS 3 " + rotationChannels + "\n";
    }
  }
  closeTo(open, 0);

  const int frames = clip.frameCount();
  out += "MOTION\nFrames: " + std::to_string(frames) + "\nFrame Time: ";
  char buf[48];
  const auto r = std::to_chars(buf, buf + sizeof buf, static_cast<double>(clip.frameTime()), std::chars_format::fixed, 7);
  out.append(buf, r.ptr);
  out += '\n';
  return out;
}

double wrapAngle(double d) {
  while (d > std::numbers::pi) d -= 2.0 * std::numbers::pi;
  while (d <= -std::numbers::pi) d += 2.0 * std::numbers::pi;
  return d;
}

// The motion lines of writeBvh, written in blocks of frames: (A) both Euler branches of every
// joint, in parallel; (B) the branch nearer the previous frame and each angle unwrapped next to
// its previous value, in order, so curves stay continuous in the reader's editor; (C) the
// text, in parallel. A and C are nearly all the work and split over two threads for long
// clips; the bytes do not depend on the split.
class MotionWriter {
 public:
  static constexpr int kBlock = 2048;

  MotionWriter(const Skeleton& s, const MotionClip& clip, const std::vector<OutJoint>& joints, const std::vector<int>& rotated,
               const std::vector<int>& moverOf, int np, bool identity, const FastEulerOrder& euler, double scale)
      : s_(s), clip_(clip), joints_(joints), rotated_(rotated), mover_of_(moverOf), np_(np), nr_(static_cast<int>(rotated.size())),
        identity_(identity), euler_(euler), scale_(scale), pose_(s) {
    const int frames = clip.frameCount();
    branches_.resize(static_cast<std::size_t>(std::min(frames, kBlock)) * nr_ * 6);
    chosen_.resize(static_cast<std::size_t>(std::min(frames, kBlock)) * nr_ * 3);
    previous_.assign(nr_, glm::dvec3(0.0));
    positions_.resize(static_cast<std::size_t>(std::min(frames, kBlock)) * np_);
    const std::size_t frameBytes = static_cast<std::size_t>(3 * np_ + 3 * nr_) * 40 + 2;
    // Each thread's text for a block goes to a buffer of its own, allocated once and never
    // zero-filled (a std::string resize would clear it every block).
    const std::size_t partBytes = frameBytes * static_cast<std::size_t>(std::min(frames, kBlock));
    parts_[0] = std::unique_ptr<char[]>(new char[partBytes]);
    parts_[1] = std::unique_ptr<char[]>(new char[partBytes]);
  }

  // Frames b0 to b0 + bn - 1 (bn at most kBlock), after those before them.
  void writeBlock(std::ostream& sink, int b0, int bn) {
    eulerBranches(b0, bn);
    chooseBranches(b0, bn);
    motionText(bn);
    sink.write(parts_[0].get(), static_cast<std::streamsize>(part_length_[0]));
    if (bn >= 256) sink.write(parts_[1].get(), static_cast<std::streamsize>(part_length_[1]));
  }

 private:
  static void runSplit(int count, const auto& work) { detail::splitInTwo(count, 256, work); }

  // A.
  void eulerBranches(int b0, int bn) {
    const int nr = nr_, np = np_;
    if (identity_) {
      runSplit(bn, [&](int, int lo, int hi) {
        for (int i = lo; i < hi; ++i) {
          for (int r = 0; r < nr; ++r) {
            float* e = &branches_[(static_cast<std::size_t>(i) * nr + r) * 6];
            float e1[3], e2[3];
            fastEuler(euler_, glm::normalize(clip_.rotation(b0 + i, joints_[rotated_[r]].source)), e1, e2);
            std::copy(e1, e1 + 3, e);
            std::copy(e2, e2 + 3, e + 3);
            if (mover_of_[r] >= 0) positions_[static_cast<std::size_t>(i) * np + mover_of_[r]] = clip_.translation(b0 + i, joints_[rotated_[r]].source);
          }
        }
      });
      return;
    }
    for (int i = 0; i < bn; ++i) {
      poseAtFrame(s_, clip_, b0 + i, pose_);
      for (int r = 0; r < nr; ++r) {
        const OutJoint& j = joints_[rotated_[r]];
        const glm::quat q = glm::normalize(j.parent < 0 ? pose_.world[j.source].rotation
                                                        : glm::inverse(pose_.world[joints_[j.parent].source].rotation) *
                                                              pose_.world[j.source].rotation);
        float* e = &branches_[(static_cast<std::size_t>(i) * nr + r) * 6];
        float e1[3], e2[3];
        fastEuler(euler_, q, e1, e2);
        std::copy(e1, e1 + 3, e);
        std::copy(e2, e2 + 3, e + 3);
      }
      positions_[static_cast<std::size_t>(i) * np] = pose_.world[joints_[0].source].translation;  // cs: the root alone
    }
  }

  // B.
  void chooseBranches(int b0, int bn) {
    const int nr = nr_;
    for (int i = 0; i < bn; ++i) {
      const int f = b0 + i;
      for (int r = 0; r < nr; ++r) {
        const float* e = &branches_[(static_cast<std::size_t>(i) * nr + r) * 6];
        glm::dvec3& prev = previous_[r];
        double d1 = 0, d2 = 0;
        for (int c = 0; c < 3; ++c) {
          d1 += std::fabs(wrapAngle(e[c] - prev[c]));
          d2 += std::fabs(wrapAngle(e[3 + c] - prev[c]));
        }
        const float* pick = f > 0 && d2 < d1 ? e + 3 : e;
        glm::dvec3 a(pick[0], pick[1], pick[2]);
        if (f > 0) {
          for (int c = 0; c < 3; ++c) a[c] = prev[c] + wrapAngle(a[c] - prev[c]);
        }
        prev = a;
        double* dst = &chosen_[(static_cast<std::size_t>(i) * nr + r) * 3];
        dst[0] = a[0];
        dst[1] = a[1];
        dst[2] = a[2];
      }
    }
  }

  // C. Numbers straight into each part's storage: at most 40 bytes a value.
  void motionText(int bn) {
    const int nr = nr_, np = np_;
    const double scale = scale_;
    runSplit(bn, [&](int t, int lo, int hi) {
      char* const begin = parts_[t].get();
      char* p = begin;
      for (int i = lo; i < hi; ++i) {
        const double* a = &chosen_[static_cast<std::size_t>(i) * nr * 3];
        for (int r = 0; r < nr; ++r) {
          if (mover_of_[r] >= 0) {
            const glm::vec3& position = positions_[static_cast<std::size_t>(i) * np + mover_of_[r]];
            for (int c = 0; c < 3; ++c) {
              if (r > 0 || c > 0) *p++ = ' ';
              p = writeNumber(p, position[c] * scale);
            }
          }
          for (int c = 0; c < 3; ++c) {
            *p++ = ' ';
            p = writeNumber(p, a[3 * r + c] * (180.0 / std::numbers::pi));
          }
        }
        *p++ = '\n';
      }
      part_length_[t] = static_cast<std::size_t>(p - begin);
    });
  }

  const Skeleton& s_;
  const MotionClip& clip_;
  const std::vector<OutJoint>& joints_;
  const std::vector<int>& rotated_;   // output joints with rotation channels
  const std::vector<int>& mover_of_;  // per rotated joint: its index among the joints with positions, or -1
  const int np_, nr_;
  const bool identity_;
  const FastEulerOrder euler_;
  const double scale_;
  Pose pose_;
  std::vector<float> branches_;
  std::vector<double> chosen_;
  std::vector<glm::dvec3> previous_;
  std::vector<glm::vec3> positions_;
  std::unique_ptr<char[]> parts_[2];
  std::size_t part_length_[2] = {0, 0};
};

}  // namespace

void writeBvh(std::ostream& sink, const Skeleton& s, const MotionClip& clip, const BvhWriteOptions& o) {
  if (clip.jointCount() != s.jointCount() || clip.frameCount() < 1) {
    throw std::invalid_argument("BVH: expected a motion of the skeleton's " + std::to_string(s.jointCount()) + " joints");
  }
  const std::string& order = o.rotation_order;
  const bool validOrder = order.size() == 3 && order.find('X') != std::string::npos && order.find('Y') != std::string::npos &&
                          order.find('Z') != std::string::npos;
  if (!validOrder) throw std::invalid_argument("rotation order: expected one of XYZ, XZY, YXZ, YZX, ZXY, ZYX, got '" + order + "'");
  const std::vector<OutJoint> joints = planJoints(s, o.names);
  const bool identity = o.names == BvhNames::kBiped;
  // Joints with position channels: the root, and (our names) every joint with a translation track.
  auto moves = [&](const OutJoint& j) { return !j.end_site && (j.parent < 0 || (identity && clip.hasTranslation(j.source))); };
  const double scale = o.units == BvhUnits::kCentimetres ? 100.0 : 1.0;
  const FastEulerOrder euler = fastEulerOrder(order.c_str());
  const std::string rotationChannels = std::string(1, order[0]) + "rotation " + order[1] + "rotation " + order[2] + "rotation";
  const std::string out = hierarchyText(joints, moves, scale, rotationChannels, clip);

  std::vector<int> rotated;  // output joints with rotation channels
  std::vector<int> moverOf;  // per rotated joint: its index among the joints with positions, or -1
  int np = 0;
  for (std::size_t k = 0; k < joints.size(); ++k) {
    if (joints[k].end_site) continue;
    rotated.push_back(static_cast<int>(k));
    moverOf.push_back(moves(joints[k]) ? np++ : -1);
  }
  MotionWriter motion(s, clip, joints, rotated, moverOf, np, identity, euler, scale);
  // The hierarchy, then the motion block by block: the whole file is never held in memory.
  sink.write(out.data(), static_cast<std::streamsize>(out.size()));
  const int frames = clip.frameCount();
  for (int b0 = 0; b0 < frames; b0 += MotionWriter::kBlock) motion.writeBlock(sink, b0, std::min(MotionWriter::kBlock, frames - b0));
  if (!sink) throw std::runtime_error("BVH: writing the motion failed");
}

std::string writeBvhLike(const BvhFile& shape, double mpu, const Skeleton& s, const MotionClip& clip) {
  if (static_cast<int>(shape.joints.size()) != s.jointCount() || clip.jointCount() != s.jointCount() || !(mpu > 0)) {
    throw std::invalid_argument("BVH: expected the skeleton read from the shape file, and a positive unit");
  }
  std::string out = "HIERARCHY\n";
  std::vector<std::string> source;
  for (const BvhJoint& j : shape.joints) source.push_back(j.name);
  const std::vector<std::string> words = bvhJointNames(source);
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
    out += j.parent < 0 ? "ROOT " + words[k] + "\n" : j.end_site ? "End Site\n" : "JOINT " + words[k] + "\n";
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
  appendNumber(out, clip.frameTime());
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
          v = clip.translation(f, static_cast<int>(k))[ch] / mpu;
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

}  // namespace kine::formats
