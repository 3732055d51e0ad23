// BVH (Biovision hierarchy) writing and reading, shaped by what real readers need (Blender,
// three.js, Assimp, fairmotion; DESIGN.md section 6): the root has OFFSET 0 0 0 and six
// channels (absolute position), other joints three rotation channels; braces alone on their
// lines; names without spaces. Rotation channels apply in the listed order as intrinsic
// rotations: "Zrotation Xrotation Yrotation" is R = Rz * Rx * Ry for column vectors.
#pragma once

#include <iosfwd>
#include <string>
#include <string_view>
#include <vector>

#include "formats/input_error.h"
#include "kine/motion_clip.h"
#include "kine/skeleton.h"

namespace kine::formats {

// biped: our names with spaces turned into underscores (Bip01_L_UpperArm).
// cs: Character Studio's BVH vocabulary (Hips, LeftHip, LeftKnee, ..., Chest, Chest2,
// LeftCollar, LeftShoulder, LeftElbow, LeftWrist, Neck, Head), no dummy above Hips, which
// 3ds Max's biped.loadMocapFile accepts. Joints it has no word for (fingers) are left out.
enum class BvhNames { kBiped, kCharacterStudio };
enum class BvhUnits { kCentimetres, kMetres };

struct BvhWriteOptions {
  BvhNames names = BvhNames::kBiped;
  BvhUnits units = BvhUnits::kCentimetres;
  std::string rotation_order = "ZXY";  // any of XYZ, XZY, YXZ, YZX, ZXY, ZYX
};
// Throws std::invalid_argument for an unknown rotation order, an invalid clip, or (cs) a
// skeleton that is not a Biped.
std::string writeBvh(const Skeleton& skeleton, const MotionClip& clip, const BvhWriteOptions& options = {});
// The same streamed to `out` block by block, never holding the whole file (a long clip's text
// runs to hundreds of megabytes). Throws std::runtime_error if the stream fails.
void writeBvh(std::ostream& out, const Skeleton& skeleton, const MotionClip& clip, const BvhWriteOptions& options = {});
BvhNames parseBvhNames(std::string_view name);  // "biped" or "cs"
// The names a BVH writer puts on its joint lines, one per name given, in order: whitespace,
// control bytes, '{' and '}' become '_', an empty name "joint", and a name equal to an
// earlier one once changed gets "_2", "_3", ... (a suffix no other name has), so every file
// kine writes reads back, joint for joint.
std::vector<std::string> bvhJointNames(const std::vector<std::string>& names);
BvhUnits parseBvhUnits(std::string_view name);  // "cm" or "m"

enum class BvhChannel { kXposition, kYposition, kZposition, kXrotation, kYrotation, kZrotation };

struct BvhJoint {
  std::string name;
  int parent = -1;
  glm::dvec3 offset{0.0};            // file units
  std::vector<BvhChannel> channels;  // empty for end sites
  bool end_site = false;
  int first_value = 0;               // index of its first channel within a frame's values
};

struct BvhFile {
  std::vector<BvhJoint> joints;      // parent before child; end sites included
  int channel_count = 0;             // values per frame
  int frames = 0;
  double frame_time = 0.0;
  std::vector<double> values;        // frames * channel_count
};

// Parses what real files contain: tabs, CRLF, leading-dot floats, exponents, names with
// spaces or colons, "{" on the joint line, 0 to 6 channels in any order, End Site with or
// without a name. Rejects truncated frames, non-finite numbers, Frame Time <= 0, unbalanced
// braces, a frame count that does not match the motion lines, unknown channels: each an
// InputError "name:line:column: expected X, found Y", as every reader throws.
BvhFile parseBvh(std::string_view text, const std::string& name);

// A motion written in the shape of an existing BVH: its names, offsets, channels (in their
// order) and units (`metres_per_unit`), so that the tools that made the file accept it back.
// `skeleton` is toAnimation(shape).skeleton, `clip` a motion of it. Throws
// std::invalid_argument if they do not match the shape.
std::string writeBvhLike(const BvhFile& shape, double metres_per_unit, const Skeleton& skeleton, const MotionClip& clip);

// BVH has no units. A plausible human standing height, in metres, for guessing them.
inline constexpr double kPlausibleHeightMin = 1.0, kPlausibleHeightMax = 2.3;

// "m", "cm", "mm", "in" or metres per unit as a number; throws std::invalid_argument.
double parseRigUnits(std::string_view units, std::string_view option = "--units");  // option: named in the message

struct BvhUnitsGuess {
  double metres_per_unit = 0.01;
  std::string name;           // "cm", ..., or the factor when no standard unit fits
  double rig_size_units = 0;  // the standing height (from the legs) or the rest's extent, in file units
};
// The standard unit (cm, m, mm, in) that makes a rig `size_units` tall a human height, the one
// nearest 1.75 m; `name` empty when none does. For BVH and glTF alike.
BvhUnitsGuess guessUnitsOfSize(double size_units);
// The standard unit (cm, m, mm, in) that makes the rig a plausible human height (1.0 to 2.3 m,
// nearest 1.75 m), else the factor that makes it 1.75 m. The height comes from the legs' bone
// lengths when the joint roles are found (any rest pose), else the rest pose's largest extent.
// Throws std::invalid_argument for a rig whose joints all sit at one point.
BvhUnitsGuess guessBvhUnits(const BvhFile& file);
// "units: cm (guessed from a 175.3-unit tall rig; --units to set)".
std::string describeUnits(const BvhUnitsGuess& guess);

struct BvhReadOptions {
  double metres_per_unit = 0.0;          // 0: guessed (guessBvhUnits)
  bool positions_add_to_offset = false;  // three.js style; Blender and Assimp replace OFFSET
};

struct BvhAnimation {
  Skeleton skeleton;  // names as in the file (repeats get _2, _3); end sites become joints named "<parent>_End"
  MotionClip clip;    // a translation track on every joint with position channels
  double metres_per_unit = 0.01;
  bool units_guessed = false;
  std::string units_note;  // describeUnits, when guessed
};
// Throws std::invalid_argument if the file has no joints, the units cannot be guessed, or a
// value overflows once scaled.
BvhAnimation toAnimation(const BvhFile& file, const BvhReadOptions& options = {});

}  // namespace kine::formats
