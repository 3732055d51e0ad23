// The Biped factory: a skeleton named, structured and parented like 3ds Max Character
// Studio's Biped (Bip01, Bip01 Pelvis, Bip01 L UpperArm, ...), in kine's conventions
// (metres, +Y up, facing +Z, T-pose rest with identity rest rotations; the character's
// left is +X). Segment lengths follow Drillis and Contini's ratios of the height.
#pragma once

#include <string>

#include "kine/skeleton.h"

namespace kine {

// Standard anthropometric ratios of the body height (Drillis and Contini, tabled in
// Winter, Biomechanics and Motor Control of Human Movement).
namespace anthropometry {
inline constexpr float kShoulderHeight = 0.818f;
inline constexpr float kChinHeight = 0.870f;
// Not Drillis and Contini's: where rigs put the head joint, the skull's pivot on the spine
// (atlanto-occipital, a little below the ears), about 0.90 H; Mixamo's, Rigify's and three.js
// rigs' Head joints stand at 0.89 to 0.91 of the height. A head joint measures a rig with
// nothing above it.
inline constexpr float kHeadJointHeight = 0.90f;
inline constexpr float kHipHeight = 0.530f;
inline constexpr float kKneeHeight = 0.285f;
inline constexpr float kAnkleHeight = 0.039f;
inline constexpr float kUpperArm = 0.186f;
inline constexpr float kForearm = 0.146f;
inline constexpr float kHand = 0.108f;
inline constexpr float kShoulderWidth = 0.259f;
inline constexpr float kHipWidth = 0.191f;
inline constexpr float kFootLength = 0.152f;
}  // namespace anthropometry

// Landmark heights and segment lengths as fractions of the height. The defaults are the
// standard anthropometric ratios (Drillis and Contini, tabled in Winter, Biomechanics and
// Motor Control of Human Movement); a character measured from its own rig has its own.
struct BipedProportions {
  float shoulder_height = anthropometry::kShoulderHeight;
  float chin_height = anthropometry::kChinHeight;
  float hip_height = anthropometry::kHipHeight;
  float knee_height = anthropometry::kKneeHeight;
  float ankle_height = anthropometry::kAnkleHeight;
  float upper_arm = anthropometry::kUpperArm;
  float forearm = anthropometry::kForearm;
  float hand = anthropometry::kHand;
  float shoulder_width = anthropometry::kShoulderWidth;
  float hip_width = anthropometry::kHipWidth;
  float foot_length = anthropometry::kFootLength;
};

// Mirrors the structure parameters of MAXScript's biped.createNew.
struct BipedOptions {
  float height = 1.75f;           // metres, (0, 3]
  int spine_links = 2;            // 1-4: Bip01 Spine, Bip01 Spine1, ...
  int neck_links = 1;             // 1-4: Bip01 Neck, Bip01 Neck1, ...
  int fingers = 1;                // 0-5 per hand: Bip01 L Finger0 (thumb), Finger1, ...
  int finger_links = 1;           // 1-3 per finger: Finger0, Finger01, Finger02
  int toes = 1;                   // 0-5 per foot: Bip01 L Toe0, ...
  int toe_links = 1;              // 1-3 per toe
  std::string root_name = "Bip01";  // a name without spaces: Bip01, Bip001, ...
  BipedProportions proportions;
};

// Throws std::invalid_argument naming the option, its value and the allowed range.
void validate(const BipedOptions& options);

// The Biped as an editable description (for callers that want to adjust it), and built.
//
// Structure: Bip01 (centre of mass, at the hips) > Pelvis > Spine links > Neck links > Head >
// HeadNub; clavicles hang under the last spine link; thighs hang under the pelvis, one on each
// side of it at the hip joints (Max parents them to Bip01 Spine in some versions; we keep the
// anatomical choice). Hands end in fingers (thumb first) and nubs, feet in toes and nubs.
// Degrees of freedom are anatomical and named (elbow and knee one DOF each); positive
// angles mean the same motion on both sides (e.g. upper arm "abduction" raises either arm).
RawSkeleton bipedDescription(const BipedOptions& options = {});
Skeleton makeBiped(const BipedOptions& options = {});

}  // namespace kine
