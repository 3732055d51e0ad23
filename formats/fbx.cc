#include "formats/fbx.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <vector>

#include <assimp/Exporter.hpp>
#include <assimp/scene.h>

#include "formats/atomic_file.h"
#include "kine/fk.h"

namespace kine::formats {

namespace {

constexpr float kCentimetres = 100.0f;  // FBX units per metre (UnitScaleFactor 1: cm)
constexpr std::size_t kHeaderSize = 27;  // "Kaydara FBX Binary  \0\x1a\0" and the version
constexpr std::size_t kRecordHead = 25;  // FBX 7.5: end offset, property count, property bytes (u64 each), name length (u8)
constexpr std::int64_t kKtimePerSecond = 46186158000;

aiVector3D toAi(const glm::vec3& v) { return aiVector3D(v.x, v.y, v.z); }
aiQuaternion toAi(const glm::quat& q) { return aiQuaternion(q.w, q.x, q.y, q.z); }

std::uint64_t readU64(const std::string& b, std::size_t at) {
  std::uint64_t v = 0;
  std::memcpy(&v, b.data() + at, sizeof v);  // little-endian hosts only (Debian amd64, arm64)
  return v;
}
void writeU64(std::string& b, std::size_t at, std::uint64_t v) { std::memcpy(b.data() + at, &v, sizeof v); }

// One node record of a binary FBX 7.5, its children parsed.
struct Record {
  std::string head_and_properties;  // name and property bytes, the three u64 left for the writer
  std::uint64_t property_count = 0, property_bytes = 0;
  std::string name;
  bool scope = false;  // a nested list (maybe empty) follows the properties
  std::vector<Record> children;
};

// Records from `at` up to `end` (exclusive) or a null record.
std::vector<Record> parseRecords(const std::string& b, std::size_t at, std::size_t end) {
  std::vector<Record> out;
  while (at + kRecordHead <= end) {
    const std::uint64_t recordEnd = readU64(b, at), count = readU64(b, at + 8), bytes = readU64(b, at + 16);
    if (recordEnd == 0) break;  // a null record: the list's end
    const std::size_t nameLength = static_cast<unsigned char>(b[at + 24]);
    const std::size_t childrenAt = at + kRecordHead + nameLength + bytes;
    if (recordEnd > end || recordEnd <= at || childrenAt > recordEnd) {
      throw std::runtime_error("FBX: a node record at byte " + std::to_string(at) + " runs past its parent");
    }
    Record r;
    r.property_count = count;
    r.property_bytes = bytes;
    r.name = b.substr(at + kRecordHead, nameLength);
    r.head_and_properties = b.substr(at + 24, 1 + nameLength + bytes);
    r.scope = childrenAt < recordEnd;
    if (r.scope) r.children = parseRecords(b, childrenAt, recordEnd);
    out.push_back(std::move(r));
    at = recordEnd;
  }
  return out;
}

// Writes `r` with a null record after its children. A record without children gets one too
// (an empty `{}`) when it had one, has no properties or is an object (under Objects): Assimp's
// reader wants a scope there (the AnimationLayer), as the FBX SDK writes it. The creation time
// stamp's fields become 1970-01-01 00:00:00, so the same motion gives the same bytes.
void emitRecord(const Record& r, const std::string& parent, std::string& out) {
  const std::size_t start = out.size();
  out.append(24, '\0');
  out += r.head_and_properties;
  if (parent == "CreationTimeStamp" && r.name != "Version" && r.property_count == 1 && r.property_bytes == 5) {
    const std::int32_t value = r.name == "Year" ? 1970 : (r.name == "Month" || r.name == "Day") ? 1 : 0;
    std::memcpy(out.data() + out.size() - sizeof value, &value, sizeof value);
  }
  for (const Record& c : r.children) emitRecord(c, r.name, out);
  if (r.scope || !r.children.empty() || r.property_count == 0 || parent == "Objects") out.append(kRecordHead, '\0');
  writeU64(out, start, out.size());
  writeU64(out, start + 8, r.property_count);
  writeU64(out, start + 16, r.property_bytes);
}

bool isBinaryFbx75(const std::string& b) {
  if (b.size() < kHeaderSize + kRecordHead || b.compare(0, 18, "Kaydara FBX Binary") != 0) return false;
  std::uint32_t version = 0;
  std::memcpy(&version, b.data() + 23, sizeof version);
  return version >= 7500;
}

// The value of GlobalSettings' P record named `name` (its last property, of type `type`:
// 'I' int32, 'D' double, 'L' int64) set in place; false when the file has no such record.
template <typename T>
bool setGlobalSetting(std::string& b, const std::string& name, char type, T value) {
  std::string key(1, 'S');
  const std::uint32_t length = static_cast<std::uint32_t>(name.size());
  key.append(reinterpret_cast<const char*>(&length), sizeof length);
  key += name;
  const std::size_t settings = b.find("GlobalSettings");
  const std::size_t at = settings == std::string::npos ? std::string::npos : b.find(key, settings);
  if (at == std::string::npos || at < kRecordHead + 1) return false;
  // The record starts where its name "P" (length 1) is just before the first property.
  const std::size_t record = at - kRecordHead - 1;
  if (b[record + 24] != 1 || b[record + 25] != 'P') return false;
  const std::size_t propertiesEnd = record + kRecordHead + 1 + readU64(b, record + 16);
  const std::size_t valueAt = propertiesEnd - sizeof(T);
  if (propertiesEnd > b.size() || b[valueAt - 1] != type) return false;
  std::memcpy(b.data() + valueAt, &value, sizeof value);
  return true;
}

// FBX's TimeMode for a rate, or 14 (custom, CustomFrameRate says it).
std::int32_t timeMode(double fps) {
  const std::pair<double, std::int32_t> modes[] = {{120, 1}, {100, 2}, {60, 3}, {50, 4}, {48, 5}, {30, 6},
                                                   {25, 10}, {24, 11}, {96, 15}, {72, 16}};
  for (const auto& [rate, mode] : modes) {
    if (std::abs(fps - rate) < 1e-3 * rate) return mode;
  }
  return 14;
}

// The scene Assimp exports: an unnamed root (the exporter writes the root's children only),
// the joints below it, one mesh skinned to every joint, one animation in seconds.
std::unique_ptr<aiScene> buildScene(const Skeleton& s, const MotionClip& clip) {
  auto scene = std::make_unique<aiScene>();
  const int joints = s.jointCount();
  scene->mRootNode = new aiNode("");
  std::vector<aiNode*> nodes(joints);
  std::vector<std::vector<aiNode*>> children(joints);
  std::vector<aiNode*> roots;
  for (int j = 0; j < joints; ++j) {
    nodes[j] = new aiNode(s.name(j));
    nodes[j]->mTransformation = aiMatrix4x4(aiVector3D(1, 1, 1), toAi(s.restRotation(j)), toAi(s.restOffset(j) * kCentimetres));
    (s.parent(j) < 0 ? roots : children[s.parent(j)]).push_back(nodes[j]);
  }
  auto attach = [](aiNode* parent, const std::vector<aiNode*>& kids) {
    if (kids.empty()) return;
    parent->mNumChildren = static_cast<unsigned>(kids.size());
    parent->mChildren = new aiNode*[kids.size()];
    for (std::size_t k = 0; k < kids.size(); ++k) {
      parent->mChildren[k] = kids[k];
      kids[k]->mParent = parent;
    }
  };
  attach(scene->mRootNode, roots);
  for (int j = 0; j < joints; ++j) attach(nodes[j], children[j]);

  // The body: each box's corners (cm, at rest), weighted 1 to its joint; 12 triangles a box.
  const Pose rest(s);
  std::vector<aiVector3D> vertices;
  std::vector<std::vector<aiVertexWeight>> weights(joints);
  for (int j = 0; j < joints; ++j) {
    if (!s.box(j)) continue;
    const Obb& box = *s.box(j);
    for (int c = 0; c < 8; ++c) {
      const glm::vec3 sign((c & 1) ? 1.0f : -1.0f, (c & 2) ? 1.0f : -1.0f, (c & 4) ? 1.0f : -1.0f);
      const glm::vec3 corner = box.center + box.axes * (sign * box.half_extents);
      weights[j].push_back(aiVertexWeight(static_cast<unsigned>(vertices.size()), 1.0f));
      vertices.push_back(toAi(rest.world[j].apply(corner) * kCentimetres));
    }
  }
  auto* mesh = new aiMesh();
  mesh->mName = "body";
  mesh->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
  mesh->mMaterialIndex = 0;
  mesh->mNumVertices = static_cast<unsigned>(vertices.size());
  mesh->mVertices = new aiVector3D[vertices.size()];
  std::copy(vertices.begin(), vertices.end(), mesh->mVertices);
  static constexpr unsigned kFaces[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                                             {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  const unsigned boxes = mesh->mNumVertices / 8;
  mesh->mNumFaces = boxes * 12;
  mesh->mFaces = new aiFace[mesh->mNumFaces];
  for (unsigned b = 0; b < boxes; ++b) {
    for (unsigned f = 0; f < 12; ++f) {
      aiFace& face = mesh->mFaces[b * 12 + f];
      face.mNumIndices = 3;
      face.mIndices = new unsigned[3]{8 * b + kFaces[f][0], 8 * b + kFaces[f][1], 8 * b + kFaces[f][2]};
    }
  }
  // Every joint a bone, so importers make one armature of them all (a joint without a box has
  // no weights). The offset matrix takes the mesh (the world, in cm) to the joint at rest.
  mesh->mNumBones = static_cast<unsigned>(joints);
  mesh->mBones = new aiBone*[joints];
  for (int j = 0; j < joints; ++j) {
    auto* bone = new aiBone();
    bone->mName = s.name(j);
    const Transform& w = rest.world[j];
    bone->mOffsetMatrix = aiMatrix4x4(aiVector3D(1, 1, 1), toAi(w.rotation), toAi(w.translation * kCentimetres)).Inverse();
    bone->mNumWeights = static_cast<unsigned>(weights[j].size());
    if (bone->mNumWeights) {
      bone->mWeights = new aiVertexWeight[bone->mNumWeights];
      std::copy(weights[j].begin(), weights[j].end(), bone->mWeights);
    }
    mesh->mBones[j] = bone;
  }
  scene->mNumMeshes = 1;
  scene->mMeshes = new aiMesh*[1]{mesh};
  // The mesh hangs on its own node beside the joints.
  auto* body = new aiNode("body");
  body->mNumMeshes = 1;
  body->mMeshes = new unsigned[1]{0};
  aiNode* root = scene->mRootNode;
  auto** grown = new aiNode*[root->mNumChildren + 1];
  std::copy(root->mChildren, root->mChildren + root->mNumChildren, grown);
  grown[root->mNumChildren] = body;
  body->mParent = root;
  delete[] root->mChildren;
  root->mChildren = grown;
  ++root->mNumChildren;
  scene->mNumMaterials = 1;
  scene->mMaterials = new aiMaterial*[1]{new aiMaterial()};

  // The motion: a key per frame on every joint, times in seconds (one tick a second).
  auto* anim = new aiAnimation();
  anim->mName = "motion";
  anim->mTicksPerSecond = 1.0;
  anim->mDuration = clip.duration();
  anim->mNumChannels = static_cast<unsigned>(joints);
  anim->mChannels = new aiNodeAnim*[joints];
  const int frames = clip.frameCount();
  for (int j = 0; j < joints; ++j) {
    auto* ch = new aiNodeAnim();
    ch->mNodeName = s.name(j);
    ch->mNumPositionKeys = ch->mNumRotationKeys = ch->mNumScalingKeys = static_cast<unsigned>(frames);
    ch->mPositionKeys = new aiVectorKey[frames];
    ch->mRotationKeys = new aiQuatKey[frames];
    ch->mScalingKeys = new aiVectorKey[frames];
    for (int f = 0; f < frames; ++f) {
      const double t = static_cast<double>(f) * clip.frameTime();
      ch->mPositionKeys[f] = aiVectorKey(t, toAi(clip.translation(f, j) * kCentimetres));
      ch->mRotationKeys[f] = aiQuatKey(t, toAi(clip.rotation(f, j)));
      ch->mScalingKeys[f] = aiVectorKey(t, aiVector3D(1, 1, 1));
    }
    anim->mChannels[j] = ch;
  }
  scene->mNumAnimations = 1;
  scene->mAnimations = new aiAnimation*[1]{anim};
  return scene;
}

}  // namespace

std::string repairAssimpFbx(const std::string& bytes) {
  if (!isBinaryFbx75(bytes)) return bytes;
  // The top-level list ends with a null record (Assimp writes that one) before the footer.
  std::size_t at = kHeaderSize;
  std::vector<Record> top;
  while (at + kRecordHead <= bytes.size() && readU64(bytes, at) != 0) {
    const std::uint64_t end = readU64(bytes, at);
    std::vector<Record> one = parseRecords(bytes, at, end);
    if (one.size() != 1) throw std::runtime_error("FBX: a top-level node record at byte " + std::to_string(at) + " is malformed");
    top.push_back(std::move(one.front()));
    at = end;
  }
  std::string out = bytes.substr(0, kHeaderSize);
  for (const Record& r : top) emitRecord(r, "", out);
  out += bytes.substr(at);  // the top-level null record and the footer
  return out;
}

std::string fbxBytes(const Skeleton& skeleton, const MotionClip& clip) {
  const std::unique_ptr<aiScene> scene = buildScene(skeleton, clip);
  Assimp::Exporter exporter;
  const aiExportDataBlob* blob = exporter.ExportToBlob(scene.get(), "fbx");
  if (!blob) throw std::runtime_error(std::string("FBX: Assimp's exporter failed: ") + exporter.GetErrorString());
  std::string bytes = repairAssimpFbx(std::string(static_cast<const char*>(blob->data), blob->size));
  const double fps = 1.0 / clip.frameTime();
  const std::int32_t mode = timeMode(fps);
  setGlobalSetting(bytes, "TimeMode", 'I', mode);
  if (mode == 14) setGlobalSetting(bytes, "CustomFrameRate", 'D', fps);
  setGlobalSetting(bytes, "TimeSpanStop", 'L', static_cast<std::int64_t>(std::llround(static_cast<double>(clip.duration()) * static_cast<double>(kKtimePerSecond))));
  return bytes;
}

void writeFbx(const Skeleton& skeleton, const MotionClip& clip, const std::string& path) {
  writeFileAtomically(path, fbxBytes(skeleton, clip));
}

}  // namespace kine::formats
