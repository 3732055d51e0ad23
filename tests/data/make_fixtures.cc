// Writes the rigs in tests/data (see README.md there): kine_make_fixtures DIR.
// Each is a rest pose (one frame) with proportions unlike the Biped's.
#include <cstdio>
#include <fstream>
#include <string>

#include <glm/gtc/quaternion.hpp>

#include "formats/bvh.h"
#include "formats/gltf.h"
#include "kine/skeleton.h"

using namespace kine;

namespace {

struct Bone {
  std::string name;
  std::string parent;
  glm::vec3 world;  // rest position, metres
};

// A skeleton from rest world positions; rest rotations identity (BVH style) or, with
// `alongX`, rotated so that each bone's local X points at its first child.
Skeleton build(const std::vector<Bone>& bones, bool alongX) {
  RawSkeleton raw;
  std::vector<glm::quat> world(bones.size(), glm::quat(1, 0, 0, 0));
  auto index = [&](const std::string& n) {
    for (std::size_t k = 0; k < bones.size(); ++k)
      if (bones[k].name == n) return static_cast<int>(k);
    return -1;
  };
  if (alongX) {
    for (std::size_t k = 0; k < bones.size(); ++k) {
      int child = -1;
      for (std::size_t c = 0; c < bones.size(); ++c)
        if (bones[c].parent == bones[k].name && child < 0) child = static_cast<int>(c);
      if (child < 0) {
        world[k] = index(bones[k].parent) >= 0 ? world[index(bones[k].parent)] : glm::quat(1, 0, 0, 0);
        continue;
      }
      const glm::vec3 x = glm::normalize(bones[child].world - bones[k].world);
      glm::vec3 up = std::fabs(x.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(0, 0, 1);
      const glm::vec3 z = glm::normalize(glm::cross(x, up)), y = glm::cross(z, x);
      world[k] = glm::normalize(glm::quat_cast(glm::mat3(x, y, z)));
    }
  }
  for (std::size_t k = 0; k < bones.size(); ++k) {
    RawJoint j;
    j.name = bones[k].name;
    j.parent = index(bones[k].parent);
    const glm::quat pw = j.parent >= 0 ? world[j.parent] : glm::quat(1, 0, 0, 0);
    const glm::vec3 pp = j.parent >= 0 ? bones[j.parent].world : glm::vec3(0);
    j.offset = j.parent >= 0 ? glm::inverse(pw) * (bones[k].world - pp) : bones[k].world;
    j.rest_rotation = glm::normalize(glm::inverse(pw) * world[k]);
    raw.joints.push_back(j);
  }
  return buildSkeleton(raw);
}

// Limbs for one side: s = +1 left (+X), -1 right.
void arm(std::vector<Bone>& b, const std::string& chest, const char* names[5], float s, glm::vec3 shoulder, float upper, float fore,
         float hand, glm::vec3 dir) {
  const glm::vec3 d = glm::normalize(glm::vec3(s * dir.x, dir.y, dir.z));
  b.push_back({names[0], chest, shoulder - glm::vec3(s * 0.12f, 0, 0)});
  b.push_back({names[1], names[0], shoulder});
  b.push_back({names[2], names[1], shoulder + d * upper});
  b.push_back({names[3], names[2], shoulder + d * (upper + fore)});
  b.push_back({names[4], names[3], shoulder + d * (upper + fore + hand)});
}

void leg(std::vector<Bone>& b, const std::string& hips, const char* names[5], float s, glm::vec3 hip, float thigh, float shin, float foot) {
  b.push_back({names[0], hips, hip});
  b.push_back({names[1], names[0], hip - glm::vec3(0, thigh, 0)});
  b.push_back({names[2], names[1], hip - glm::vec3(0, thigh + shin, 0)});
  b.push_back({names[3], names[2], glm::vec3(hip.x, 0.02f, hip.z + foot)});
  b.push_back({names[4], names[3], glm::vec3(hip.x, 0.02f, hip.z + foot + 0.06f)});
  (void)s;
}

void write(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
  std::printf("wrote %s\n", path.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  const std::string dir = argc > 1 ? argv[1] : ".";
  {
    // CMU-like: 1.60 m, long legs, short arms, hip joints off the pelvis, T-pose, ZYX channels.
    std::vector<Bone> b{{"Hips", "", {0, 0.92f, 0}}};
    const char* ll[] = {"LHipJoint", "LeftUpLeg", "LeftLeg", "LeftFoot", "LeftToeBase"};
    const char* rl[] = {"RHipJoint", "RightUpLeg", "RightLeg", "RightFoot", "RightToeBase"};
    b.push_back({"LHipJoint", "Hips", {0.0f, 0.92f, 0}});
    b.push_back({"LeftUpLeg", "LHipJoint", {0.09f, 0.90f, 0}});
    b.push_back({"LeftLeg", "LeftUpLeg", {0.09f, 0.48f, 0}});
    b.push_back({"LeftFoot", "LeftLeg", {0.09f, 0.07f, 0}});
    b.push_back({"LeftToeBase", "LeftFoot", {0.09f, 0.02f, 0.13f}});
    b.push_back({"RHipJoint", "Hips", {0.0f, 0.92f, 0}});
    b.push_back({"RightUpLeg", "RHipJoint", {-0.09f, 0.90f, 0}});
    b.push_back({"RightLeg", "RightUpLeg", {-0.09f, 0.48f, 0}});
    b.push_back({"RightFoot", "RightLeg", {-0.09f, 0.07f, 0}});
    b.push_back({"RightToeBase", "RightFoot", {-0.09f, 0.02f, 0.13f}});
    (void)ll;
    (void)rl;
    b.push_back({"LowerBack", "Hips", {0, 0.95f, 0}});
    b.push_back({"Spine", "LowerBack", {0, 1.08f, 0}});
    b.push_back({"Spine1", "Spine", {0, 1.22f, 0}});
    b.push_back({"Neck", "Spine1", {0, 1.36f, 0}});
    b.push_back({"Neck1", "Neck", {0, 1.42f, 0}});
    b.push_back({"Head", "Neck1", {0, 1.47f, 0}});
    b.push_back({"HeadEnd", "Head", {0, 1.60f, 0}});
    const char* la[] = {"LeftShoulder", "LeftArm", "LeftForeArm", "LeftHand", "LeftFingerBase"};
    const char* ra[] = {"RightShoulder", "RightArm", "RightForeArm", "RightHand", "RightFingerBase"};
    arm(b, "Spine1", la, 1, {0.17f, 1.33f, 0}, 0.25f, 0.22f, 0.07f, {1, 0, 0});
    arm(b, "Spine1", ra, -1, {-0.17f, 1.33f, 0}, 0.25f, 0.22f, 0.07f, {1, 0, 0});
    const Skeleton s = build(b, false);
    formats::BvhWriteOptions o;
    o.rotation_order = "ZYX";
    write(dir + "/cmu_like.bvh", formats::writeBvh(s, buildClip(s, makeRestClip(s, 1, 1.0f / 120.0f)), o));
  }
  {
    // Mixamo-like: 1.85 m, arms in an A-pose (45 degrees down), a three-link spine.
    std::vector<Bone> b{{"mixamorig:Hips", "", {0, 1.02f, 0}}};
    const char* ll[] = {"mixamorig:LeftUpLeg", "mixamorig:LeftLeg", "mixamorig:LeftFoot", "mixamorig:LeftToeBase", "mixamorig:LeftToe_End"};
    const char* rl[] = {"mixamorig:RightUpLeg", "mixamorig:RightLeg", "mixamorig:RightFoot", "mixamorig:RightToeBase", "mixamorig:RightToe_End"};
    leg(b, "mixamorig:Hips", ll, 1, {0.10f, 0.97f, 0}, 0.46f, 0.45f, 0.12f);
    leg(b, "mixamorig:Hips", rl, -1, {-0.10f, 0.97f, 0}, 0.46f, 0.45f, 0.12f);
    b.push_back({"mixamorig:Spine", "mixamorig:Hips", {0, 1.12f, 0}});
    b.push_back({"mixamorig:Spine1", "mixamorig:Spine", {0, 1.24f, 0}});
    b.push_back({"mixamorig:Spine2", "mixamorig:Spine1", {0, 1.37f, 0}});
    b.push_back({"mixamorig:Neck", "mixamorig:Spine2", {0, 1.55f, 0}});
    b.push_back({"mixamorig:Head", "mixamorig:Neck", {0, 1.64f, 0}});
    b.push_back({"mixamorig:HeadTop_End", "mixamorig:Head", {0, 1.85f, 0}});
    const char* la[] = {"mixamorig:LeftShoulder", "mixamorig:LeftArm", "mixamorig:LeftForeArm", "mixamorig:LeftHand", "mixamorig:LeftHandIndex1"};
    const char* ra[] = {"mixamorig:RightShoulder", "mixamorig:RightArm", "mixamorig:RightForeArm", "mixamorig:RightHand", "mixamorig:RightHandIndex1"};
    arm(b, "mixamorig:Spine2", la, 1, {0.19f, 1.50f, 0}, 0.30f, 0.27f, 0.10f, {1, -1, 0});
    arm(b, "mixamorig:Spine2", ra, -1, {-0.19f, 1.50f, 0}, 0.30f, 0.27f, 0.10f, {1, -1, 0});
    const Skeleton s = build(b, false);
    write(dir + "/mixamo_apose.bvh", formats::writeBvh(s, buildClip(s, makeRestClip(s, 1, 1.0f / 30.0f))));
  }
  {
    // Bones along X, arms hanging, engine-style names (pelvis, spine_01, upperarm_l, ...): 1.55 m.
    std::vector<Bone> b{{"root", "", {0, 0.0f, 0}}, {"pelvis", "root", {0, 0.84f, 0}}};
    const char* ll[] = {"thigh_l", "calf_l", "foot_l", "ball_l", "toe_end_l"};
    const char* rl[] = {"thigh_r", "calf_r", "foot_r", "ball_r", "toe_end_r"};
    leg(b, "pelvis", ll, 1, {0.09f, 0.80f, 0}, 0.38f, 0.36f, 0.11f);
    leg(b, "pelvis", rl, -1, {-0.09f, 0.80f, 0}, 0.38f, 0.36f, 0.11f);
    b.push_back({"spine_01", "pelvis", {0, 0.92f, 0}});
    b.push_back({"spine_02", "spine_01", {0, 1.06f, 0}});
    b.push_back({"neck_01", "spine_02", {0, 1.30f, 0}});
    b.push_back({"head", "neck_01", {0, 1.38f, 0}});
    b.push_back({"head_end", "head", {0, 1.55f, 0}});
    const char* la[] = {"clavicle_l", "upperarm_l", "lowerarm_l", "hand_l", "middle_01_l"};
    const char* ra[] = {"clavicle_r", "upperarm_r", "lowerarm_r", "hand_r", "middle_01_r"};
    arm(b, "spine_02", la, 1, {0.18f, 1.26f, 0}, 0.27f, 0.23f, 0.08f, {0.05f, -1, 0});
    arm(b, "spine_02", ra, -1, {-0.18f, 1.26f, 0}, 0.27f, 0.23f, 0.08f, {0.05f, -1, 0});
    const Skeleton s = build(b, true);
    formats::GltfWriteOptions o;
    o.binary = true;
    o.generator = "kine make_fixtures";
    formats::writeGltf(s, buildClip(s, makeRestClip(s, 1, 1.0f / 30.0f)), nullptr, dir + "/bones_along_x.glb", o);
    std::printf("wrote %s/bones_along_x.glb\n", dir.c_str());
  }
  return 0;
}
