#include "formats/crowd.h"

#include "kine/obb.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <utility>
#include <stdexcept>

namespace kine::formats {

int crowdFrameCount(const std::vector<CrowdMember>& crowd) {
  int frames = 0;
  for (const CrowdMember& m : crowd) frames = std::max(frames, m.offset_frames + m.clip->frameCount());
  return frames;
}

CrowdSharing crowdSharing(const std::vector<CrowdMember>& crowd) {
  CrowdSharing out;
  std::map<const MotionClip*, int> variants;
  std::map<const Skeleton*, int> characters;
  for (std::size_t k = 0; k < crowd.size(); ++k) {
    const auto v = variants.emplace(crowd[k].clip, static_cast<int>(variants.size()));
    if (v.second) out.first_member_of_variant.push_back(static_cast<int>(k));
    out.variant_of.push_back(v.first->second);
    const auto c = characters.emplace(crowd[k].skeleton, static_cast<int>(characters.size()));
    if (c.second) out.first_member_of_character.push_back(static_cast<int>(k));
    out.character_of.push_back(c.first->second);
  }
  return out;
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

namespace {

std::uint64_t jointsOf(const CrowdMember& m) { return static_cast<std::uint64_t>(m.skeleton ? m.skeleton->jointCount() : 0); }
std::uint64_t framesOf(const CrowdMember& m) { return static_cast<std::uint64_t>(m.clip ? std::max(0, m.clip->frameCount()) : 0); }

// The glTF's buffer and its JSON, apart: they take different memory to build.
struct GltfEstimate {
  std::uint64_t buffer = 0, json = 2048;  // the asset, scene, animation and buffer headers
};
GltfEstimate estimateGltf(const std::vector<CrowdMember>& crowd) {
  const CrowdSharing sharing = crowdSharing(crowd);
  GltfEstimate e;
  // Per variant: a rotation per joint and a translation per track at each of its frames, with
  // an accessor and a view in the JSON per channel.
  for (const int k : sharing.first_member_of_variant) {
    const std::uint64_t joints = jointsOf(crowd[k]), frames = framesOf(crowd[k]);
    e.buffer += frames * (joints * 16 + 12);
    e.json += joints * 220;
  }
  // Per variant's scene: a rotation per hinge and a translation per mover at each frame, and
  // its boxes' meshes (36 vertices of 24 bytes; shared by size, counted per variant).
  for (const int k : sharing.first_member_of_variant) {
    if (!crowd[k].scene) continue;
    const std::uint64_t frames = framesOf(crowd[k]);
    e.buffer += frames * (16 * crowd[k].scene->hinges.size() + 12 * crowd[k].scene->movers.size()) + crowd[k].scene->objects.size() * 36 * 24;
    e.json += 400 * (crowd[k].scene->hinges.size() + crowd[k].scene->movers.size() + crowd[k].scene->objects.size());
  }
  // Per character: inverse bind matrices and the body boxes (36 vertices of 44 bytes each).
  for (const int k : sharing.first_member_of_character) {
    e.buffer += jointsOf(crowd[k]) * (64 + 36 * 44);
    e.json += 1000;
  }
  // Per user's character: its file's data once (at most its size), and per variant of it the
  // keys of its joint nodes (a rotation, a translation and a scale per joint and frame).
  std::set<const CrowdRig*> rigs;
  for (const CrowdMember& m : crowd) {
    if (!m.rig || !rigs.insert(m.rig).second) continue;
    std::error_code error;
    const std::uintmax_t size = std::filesystem::file_size(m.rig->file, error);
    e.buffer += error ? 0 : static_cast<std::uint64_t>(size);
    e.json += 200 * static_cast<std::uint64_t>(m.rig->character.joint_nodes.size()) + 4096;
  }
  for (const int k : sharing.first_member_of_variant) {
    if (!crowd[k].rig) continue;
    e.buffer += framesOf(crowd[k]) * crowd[k].rig->character.joint_nodes.size() * 40;
    e.json += crowd[k].rig->character.joint_nodes.size() * 660;
  }
  for (const CrowdMember& m : crowd) {
    if (m.rig) e.json += m.rig->character.joint_nodes.size() * (kGltfJointJsonBytes + 3 * 220) + 2000;
  }
  // Per distinct start and length: the key times.
  std::set<std::pair<int, std::uint64_t>> times;
  for (const CrowdMember& m : crowd) {
    if (!times.insert({m.offset_frames, framesOf(m)}).second) continue;
    e.buffer += framesOf(m) * 4;
    e.json += 220;
  }
  // Per member, in the JSON: a node per joint (name, translation, rotation, children), its skin
  // and mesh objects, and a channel and sampler per joint and path.
  for (const CrowdMember& m : crowd) {
    e.json += jointsOf(m) * (kGltfJointJsonBytes + m.label.size()) + 800 + 2 * m.label.size();
    if (m.scene) e.json += 300 * (m.scene->objects.size() + 2 * m.scene->hinges.size() + 2 * m.scene->movers.size());
  }
  return e;
}

}  // namespace

std::uint64_t estimateCrowdGltfBytes(const std::vector<CrowdMember>& crowd) {
  const GltfEstimate e = estimateGltf(crowd);
  return e.buffer + e.json;
}

std::uint64_t estimateCrowdMaxScriptBytes(const std::vector<CrowdMember>& crowd) {
  const CrowdSharing sharing = crowdSharing(crowd);
  std::uint64_t bytes = 4096;  // the header and the function that plays a table
  for (const int k : sharing.first_member_of_variant) {
    const std::uint64_t sceneKeys = crowd[k].scene ? crowd[k].scene->hinges.size() + crowd[k].scene->movers.size() : 0;
    bytes += framesOf(crowd[k]) * ((jointsOf(crowd[k]) + sceneKeys) * kMaxScriptKeyBytes + 60) + 200;
  }
  for (const CrowdMember& m : crowd) {
    bytes += jointsOf(m) * 40 + 800 + 2 * m.label.size();
    if (m.scene) bytes += 400 * (m.scene->objects.size() + m.scene->hinges.size() + m.scene->movers.size());
  }
  return bytes;
}

std::uint64_t estimateCrowdMemoryBytes(const std::vector<CrowdMember>& crowd, bool gltf, bool maxscript) {
  const CrowdSharing sharing = crowdSharing(crowd);
  std::uint64_t bytes = std::uint64_t{16} << 20, largestTable = 0;  // the program and what it has read
  for (const int k : sharing.first_member_of_variant) {
    const std::uint64_t frames = framesOf(crowd[k]), joints = jointsOf(crowd[k]);
    bytes += frames * joints * 28 + (std::uint64_t{1} << 18);  // its action as read, and its clip: a rotation and a translation per joint and frame
    largestTable = std::max(largestTable, frames * (joints * kMaxScriptKeyBytes + 60));
  }
  if (gltf) {
    const GltfEstimate e = estimateGltf(crowd);
    bytes += kGltfBufferMemoryFactor * e.buffer + kGltfJsonMemoryFactor * e.json;
  }
  if (maxscript) bytes += 2 * largestTable + 2 * (std::uint64_t{1} << 16);
  return bytes;
}

CrowdFootprint crowdFootprint(const CrowdMember& m, float margin) {
  CrowdFootprint f{1e30f, -1e30f, 1e30f, -1e30f};
  const auto grow = [&f](const glm::vec3& p, float by) {
    f.min_x = std::min(f.min_x, p.x - by);
    f.max_x = std::max(f.max_x, p.x + by);
    f.min_z = std::min(f.min_z, p.z - by);
    f.max_z = std::max(f.max_z, p.z + by);
  };
  for (const glm::vec3& p : worldPositions(*m.skeleton, *m.clip)) grow(p, margin);
  if (m.scene) {
    std::vector<float> angles(m.scene->hinges.size(), 0.0f);
    std::vector<glm::vec3> movers(m.scene->movers.size(), glm::vec3(0.0f));
    for (int frame = 0; frame < m.clip->frameCount(); ++frame) {
      for (std::size_t h = 0; h < angles.size(); ++h) angles[h] = static_cast<int>(h) < m.clip->hingeCount() ? m.clip->hinge(frame, static_cast<int>(h)) : 0.0f;
      for (std::size_t v = 0; v < movers.size(); ++v) movers[v] = static_cast<int>(v) < m.clip->moverCount() ? m.clip->mover(frame, static_cast<int>(v)) : glm::vec3(0.0f);
      for (int o = 0; o < static_cast<int>(m.scene->objects.size()); ++o) {
        glm::vec3 corner[8];
        corners(worldBox(*m.scene, o, angles, movers), corner);
        for (const glm::vec3& c : corner) grow(c, 0.0f);
      }
    }
  }
  return f;
}

CrowdLayout crowdLayout(const std::vector<CrowdFootprint>& footprints, const std::string& layout, float spacing, float gap) {
  CrowdLayout out;
  const int n = static_cast<int>(footprints.size());
  if (n == 0) return out;
  // Neighbour b right of a: a.max_x + x_a + gap <= b.min_x + x_b for every pair; a row behind
  // (-Z): b.max_z + z_b + gap <= a.min_z + z_a.
  float maxX = -1e30f, minX = 1e30f, maxZ = -1e30f, minZ = 1e30f;
  for (const CrowdFootprint& f : footprints) {
    maxX = std::max(maxX, f.max_x);
    minX = std::min(minX, f.min_x);
    maxZ = std::max(maxZ, f.max_z);
    minZ = std::min(minZ, f.min_z);
  }
  out.column_spacing = std::max(spacing, maxX - minX + gap);
  out.row_spacing = std::max(spacing, maxZ - minZ + gap);
  const int columns = layout == "line" ? n : static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
  const int rows = (n + columns - 1) / columns;
  for (int k = 0; k < n; ++k) {
    const int row = k / columns, column = k % columns;
    out.places.push_back({(static_cast<float>(column) - 0.5f * static_cast<float>(columns - 1)) * out.column_spacing, 0.0f,
                          -(static_cast<float>(row) - 0.5f * static_cast<float>(rows - 1)) * out.row_spacing});
  }
  return out;
}

void checkCrowd(const std::vector<CrowdMember>& crowd) {
  if (crowd.empty()) throw std::invalid_argument("crowd: expected at least one character, got none");
  std::set<std::string> roots;
  std::map<const MotionClip*, const Skeleton*> clipSkeleton;
  std::map<const MotionClip*, const Scene*> clipScene;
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
    const auto [variant, first] = clipSkeleton.emplace(m.clip, m.skeleton);
    if (!first && variant->second != m.skeleton) throw std::invalid_argument(which + ": expected one skeleton per clip, got the clip of another skeleton");
    const auto [scene, firstScene] = clipScene.emplace(m.clip, m.scene);
    if (!firstScene && scene->second != m.scene) throw std::invalid_argument(which + ": expected one scene per clip, got the clip in another scene");
    if (std::fabs(m.clip->frameTime() - crowd[0].clip->frameTime()) > 1e-9f) {
      throw std::invalid_argument(which + ": expected the frame time of the others");
    }
    if (m.rig && (!m.rig_clip || m.rig_clip->jointCount() != m.rig->character.skeleton.jointCount() ||
                  m.rig_clip->frameCount() != m.clip->frameCount() ||
                  m.rig->character.joint_nodes.size() != static_cast<std::size_t>(m.rig->character.skeleton.jointCount()))) {
      throw std::invalid_argument(which + ": expected a motion of its character's " + std::to_string(m.rig->character.skeleton.jointCount()) +
                                  " joints on its clip's frames");
    }
  }
}

}  // namespace kine::formats
