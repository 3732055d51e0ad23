// Prints where a motion file's hips are, in metres in the world, at frame 10.
// Usage: hips_at_frame_10 FILE (.bvh, .gltf, .glb or a kine action.json)
#include <cstdio>

#include "formats/input_error.h"
#include "formats/motion_file.h"
#include "kine/fk.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s MOTION_FILE\n", argv[0]);
    return 2;
  }
  try {
    const kine::formats::MotionFile m = kine::formats::readMotion(argv[1]);
    for (const std::string& note : m.notes) std::fprintf(stderr, "%s: %s\n", argv[1], note.c_str());
    const int hips = m.roles.joint(kine::Role::kHips);
    if (hips < 0 || m.clip.frameCount() < 11) {
      std::fprintf(stderr, "%s: expected hips and at least 11 frames, found %d frames\n", argv[1], m.clip.frameCount());
      return 2;
    }
    kine::Pose pose(m.skeleton);
    kine::poseAtFrame(m.skeleton, m.clip, 10, pose);
    const glm::vec3 p = pose.world[hips].translation;
    std::printf("frame 10 at %.6f s: %s at %.6f %.6f %.6f m\n", m.start_time_s + 10 * m.clip.frameTime(), m.skeleton.name(hips).c_str(), p.x,
                p.y, p.z);
    return 0;
  } catch (const kine::formats::InputError& e) {
    std::fprintf(stderr, "%s\n", e.what());  // "FILE:LINE:COLUMN: expected X, found Y"
    return 2;
  }
}
