// The one side enum: which side of the body a joint, limb or contact is on. Roles, IK chains,
// the Biped vocabulary and the door task all use it.
#pragma once

namespace kine {

enum class Side { kCenter, kLeft, kRight };

}  // namespace kine
