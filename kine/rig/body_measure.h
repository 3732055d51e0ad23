// Measuring a rig's body along its bones, so that any rest pose gives the same answer (T, A,
// arms down, bones along X, lying down): segment lengths by joint role, widths between the
// left and right roles, and the standing height they imply. Used to guess a file's units, to
// learn on a character's proportions and to scale root motion when retargeting.
#pragma once

#include <glm/vec3.hpp>

#include "kine/biped.h"
#include "kine/rig/roles.h"
#include "kine/skeleton.h"

namespace kine {

struct BodyMeasure {
  // Rest bone lengths in metres (or the rig's units), averaged over both sides.
  float thigh = 0, shin = 0, upper_arm = 0, forearm = 0, hand = 0;  // hip-knee, knee-ankle, ...
  float trunk = 0;           // along the bones from the hips joint to the chest (the joint above both arms)
  float shoulder_width = 0;  // between the upper arm joints (not upright: along the bones)
  float hip_width = 0;       // between the hip (thigh) joints (not upright: along the bones)
  float hips_to_head = 0;    // along the bones from the hips joint to the head joint; 0 without a head
  // The rest stands upright: both legs point down (-Y) and the trunk up, within 18 degrees.
  bool upright = false;
  float ground = 0;  // upright: the lowest joint's height at rest
  // Upright: the rest pose's height, lowest joint to highest (to the head joint / 0.90, the skull's pivot, when
  // nothing is above the head joint). Otherwise the standing height the
  // bones imply: ankle (0.039 H) + shin + thigh + hips to the head joint (0.90 H); or,
  // without a head, from the legs alone ((thigh + shin) / (0.530 - 0.039)).
  float height = 0;
};

// Requires the body roles (requireBodyRoles throws std::invalid_argument otherwise).
BodyMeasure measureBody(const Skeleton& skeleton, const RoleMap& roles);

// A size for any rig, human or not: the standing height from the legs when the body roles are
// there, else the largest extent of the rest pose. 0 for a rig whose joints all sit at one point.
float rigSize(const Skeleton& skeleton);

// The rest pose's extent along each axis (highest joint less lowest), in the rig's units.
glm::vec3 restExtent(const Skeleton& skeleton);
// The rest stands along Z rather than Y (a Z-up file, as Blender's exporter writes an
// armature built in Blender): its Z extent is over 1.5 times its Y extent.
bool restStandsAlongZ(const Skeleton& skeleton);

// A Biped with another rig's height and proportions, measured along its bones by joint role
// (measureBody: the height the bones imply, knee, hip, shoulder and chin heights stacked from
// the standard ankle height by shin, thigh, trunk and hips-to-head lengths, arm segment
// lengths, shoulder and hip widths), so any rest pose works: what the door task learns on for
// that character. The height is the rig's as measured, even one no Biped may have (the caller
// rescales it). Throws std::invalid_argument when the rig lacks the body roles or gives
// impossible proportions.
BipedOptions bipedLike(const Skeleton& rig, const RoleMap& roles);

}  // namespace kine
