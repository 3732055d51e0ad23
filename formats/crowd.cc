#include "formats/crowd.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

namespace kine::formats {

int crowdFrameCount(const std::vector<CrowdMember>& crowd) {
  int frames = 0;
  for (const CrowdMember& m : crowd) frames = std::max(frames, m.offset_frames + m.clip->frameCount());
  return frames;
}

std::vector<int> crowdKeyFrames(const CrowdMember& member, int frames) {
  std::vector<int> keys(static_cast<std::size_t>(frames));
  const int last = member.clip->frameCount() - 1;
  for (int g = 0; g < frames; ++g) keys[g] = std::clamp(g - member.offset_frames, 0, last);
  return keys;
}

std::vector<std::string> crowdJointNames(const CrowdMember& member) {
  const Skeleton& s = *member.skeleton;
  const std::string& root = s.name(0);
  std::vector<std::string> names;
  for (int j = 0; j < s.jointCount(); ++j) {
    const std::string& n = s.name(j);
    if (member.root_name.empty()) names.push_back(n);
    else names.push_back(n.rfind(root, 0) == 0 ? member.root_name + n.substr(root.size()) : member.root_name + " " + n);
  }
  return names;
}

std::uint64_t estimateCrowdGltfBytes(const std::vector<CrowdMember>& crowd) {
  const auto frames = static_cast<std::uint64_t>(std::max(0, crowdFrameCount(crowd)));
  std::uint64_t bytes = frames * 4;  // the shared time accessor
  for (const CrowdMember& m : crowd) {
    const auto joints = static_cast<std::uint64_t>(m.skeleton ? m.skeleton->jointCount() : 0);
    bytes += frames * (joints * 16 + 12);  // a rotation per joint, the root's translation
    bytes += joints * (64 + 2400);         // inverse bind matrices, a body box (vertices, indices), its node and channels in the JSON
  }
  return bytes;
}

std::uint64_t estimateCrowdMaxScriptBytes(const std::vector<CrowdMember>& crowd) {
  const auto frames = static_cast<std::uint64_t>(std::max(0, crowdFrameCount(crowd)));
  std::uint64_t bytes = 0;
  for (const CrowdMember& m : crowd) {
    const auto joints = static_cast<std::uint64_t>(m.skeleton ? m.skeleton->jointCount() : 0);
    bytes += frames * (joints * kMaxScriptKeyBytes + 40) + joints * 400;
  }
  return bytes;
}

void checkCrowd(const std::vector<CrowdMember>& crowd) {
  if (crowd.empty()) throw std::invalid_argument("crowd: expected at least one character, got none");
  std::set<std::string> roots;
  for (std::size_t k = 0; k < crowd.size(); ++k) {
    const CrowdMember& m = crowd[k];
    const std::string which = "crowd: character " + std::to_string(k + 1) + " (" + m.label + ")";
    if (!m.skeleton || !m.clip || m.clip->frameCount() < 1 || m.clip->jointCount() != m.skeleton->jointCount()) {
      throw std::invalid_argument(which + ": expected a skeleton and a motion of its joints");
    }
    if (m.offset_frames < 0) throw std::invalid_argument(which + ": expected an offset of 0 frames or more, got " + std::to_string(m.offset_frames));
    if (!roots.insert(m.root_name.empty() ? m.skeleton->name(0) : m.root_name).second) {
      throw std::invalid_argument(which + ": expected a root name of its own, got '" + m.root_name + "' again");
    }
    if (std::fabs(m.clip->frameTime() - crowd[0].clip->frameTime()) > 1e-9f) {
      throw std::invalid_argument(which + ": expected the frame time of the others");
    }
  }
}

}  // namespace kine::formats
