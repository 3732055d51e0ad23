// A parsed BVH turned into a skeleton and a motion clip: units, position channels on any
// joint as translation tracks, rotation channels in their listed order.
#include "formats/bvh.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>
#include <unordered_set>

#include <glm/gtc/quaternion.hpp>

#include "formats/detail/two_threads.h"
#include "kine/rig/body_measure.h"

namespace kine::formats {

namespace {

Skeleton skeletonOf(const BvhFile& f, double metresPerUnit, bool addPositions) {
  RawSkeleton raw;
  std::unordered_set<std::string> names;
  for (const BvhJoint& j : f.joints) {
    RawJoint r;
    r.name = j.name;
    for (int k = 2; !names.insert(r.name).second; ++k) r.name = j.name + "_" + std::to_string(k);
    r.parent = j.parent;
    glm::dvec3 offset = j.offset;
    // A moving joint whose OFFSET is left at zero (some exporters put the whole position in the
    // channels): its rest is where the first frame puts it.
    if (j.parent >= 0 && f.frames > 0 && offset == glm::dvec3(0.0)) {
      for (std::size_t c = 0; c < j.channels.size(); ++c) {
        const int axis = static_cast<int>(j.channels[c]);
        if (axis < 3) offset[axis] = (addPositions ? offset[axis] : 0.0) + f.values[j.first_value + c];
      }
    }
    r.offset = glm::vec3(offset * metresPerUnit);
    raw.joints.push_back(r);
  }
  return buildSkeleton(raw);
}

}  // namespace

double parseRigUnits(std::string_view u, std::string_view option) {
  if (u == "m") return 1.0;
  if (u == "cm") return 0.01;
  if (u == "mm") return 0.001;
  if (u == "in") return 0.0254;
  double v = 0;
  const auto r = std::from_chars(u.data(), u.data() + u.size(), v);
  if (r.ec == std::errc() && r.ptr == u.data() + u.size() && std::isfinite(v) && v >= 1e-6 && v <= 1e6) return v;
  throw std::invalid_argument(std::string(option) + ": expected m, cm, mm, in or metres per unit (a number from 1e-6 to 1e6), got '" + std::string(u) + "'");
}

BvhUnitsGuess guessUnitsOfSize(double size) {
  BvhUnitsGuess g;
  g.rig_size_units = size;
  static const std::pair<const char*, double> units[] = {{"cm", 0.01}, {"m", 1.0}, {"mm", 0.001}, {"in", 0.0254}};
  double best = 1e300;
  for (const auto& [name, mpu] : units) {
    const double h = size * mpu;
    if (h < kPlausibleHeightMin || h > kPlausibleHeightMax) continue;
    const double d = std::fabs(std::log(h / 1.75));
    if (d < best) {
      best = d;
      g.metres_per_unit = mpu;
      g.name = name;
    }
  }
  return g;
}

BvhUnitsGuess guessBvhUnits(const BvhFile& f) {
  if (f.joints.empty()) throw std::invalid_argument("BVH: expected at least one joint");
  const double size = rigSize(skeletonOf(f, 1.0, false));
  if (!(size > 0) || !std::isfinite(size)) {
    throw std::invalid_argument("BVH: expected a rig with a size, found all joints at one point");
  }
  BvhUnitsGuess g = guessUnitsOfSize(size);
  if (g.name.empty()) {
    g.metres_per_unit = 1.75 / size;
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", g.metres_per_unit);
    g.name = buf;
  }
  return g;
}

std::string describeUnits(const BvhUnitsGuess& g) {
  char buf[200];
  const bool standard = g.name == "m" || g.name == "cm" || g.name == "mm" || g.name == "in";
  if (standard) {
    std::snprintf(buf, sizeof buf, "units: %s (guessed from a %.*f-unit tall rig; --units to set)", g.name.c_str(), g.rig_size_units < 10 ? 2 : 1, g.rig_size_units);
  } else {
    std::snprintf(buf, sizeof buf,
                  "units: %s m per unit (guessed from a %.*f-unit tall rig, which no standard unit makes a human height; "
                  "scaled to 1.75 m; --units to set)",
                  g.name.c_str(), g.rig_size_units < 10 ? 2 : 1, g.rig_size_units);
  }
  return buf;
}

BvhAnimation toAnimation(const BvhFile& f, const BvhReadOptions& o) {
  if (f.joints.empty()) throw std::invalid_argument("BVH: expected at least one joint");
  BvhAnimation a;
  if (o.metres_per_unit > 0) {
    a.metres_per_unit = o.metres_per_unit;
  } else {
    const BvhUnitsGuess g = guessBvhUnits(f);
    a.metres_per_unit = g.metres_per_unit;
    a.units_guessed = true;
    a.units_note = describeUnits(g);
  }
  const double mpu = a.metres_per_unit;
  a.skeleton = skeletonOf(f, mpu, o.positions_add_to_offset);
  const Skeleton& skel = a.skeleton;
  const int frames = std::max(f.frames, 1);
  RawClip clip;
  clip.frame_time = static_cast<float>(f.frame_time > 0 ? f.frame_time : 1.0 / 30.0);
  clip.frames = frames;
  clip.joint_count = skel.jointCount();
  clip.rotations.assign(static_cast<std::size_t>(frames) * skel.jointCount(), glm::quat(1, 0, 0, 0));
  clip.track_of_joint.assign(skel.jointCount(), -1);
  // A translation track for every joint with a position channel, on any joint.
  for (std::size_t ji = 0; ji < f.joints.size(); ++ji) {
    for (BvhChannel c : f.joints[ji].channels) {
      if (static_cast<int>(c) < 3) {
        clip.track_of_joint[ji] = clip.track_count++;
        break;
      }
    }
  }
  clip.translations.resize(static_cast<std::size_t>(frames) * clip.track_count);
  for (std::size_t ji = 0; ji < f.joints.size(); ++ji) {
    const int t = clip.track_of_joint[ji];
    if (t < 0) continue;
    for (int fr = 0; fr < frames; ++fr) clip.translations[static_cast<std::size_t>(fr) * clip.track_count + t] = skel.restOffset(static_cast<int>(ji));
  }
  // Frames are independent: two threads take half each for long files.
  auto convert = [&](int, int begin, int end) {
    for (int fr = begin; fr < end; ++fr) {
      const double* v = f.values.data() + static_cast<std::size_t>(fr) * f.channel_count;
      for (std::size_t ji = 0; ji < f.joints.size(); ++ji) {
        const BvhJoint& j = f.joints[ji];
        if (j.channels.empty()) continue;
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
        clip.rotation(fr, static_cast<int>(ji)) = q;
        const int t = clip.track_of_joint[ji];
        if (t >= 0) clip.translations[static_cast<std::size_t>(fr) * clip.track_count + t] = glm::vec3(pos * mpu);
      }
    }
  };
  detail::splitInTwo(f.frames, 512, convert);
  try {
    a.clip = buildClip(skel, std::move(clip));
  } catch (const std::invalid_argument& e) {
    // Finite values in the file can still overflow once scaled.
    throw std::invalid_argument(std::string("BVH: ") + e.what());
  }
  return a;
}

}  // namespace kine::formats
