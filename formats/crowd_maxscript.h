// A crowd as one MAXScript: each character a Biped of its own (biped.createNew at its place,
// its root renamed so that the Bipeds' nodes keep apart), keyed at every frame of the crowd's
// timeline as kine export keys one (formats/maxscript.h): its first pose held until its
// offset, its last after its action ends. No scene objects: the crowd is the characters.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "formats/crowd.h"

namespace kine::formats {

// Throws std::invalid_argument for a crowd checkCrowd refuses or a skeleton that is not a Biped.
std::string writeCrowdMaxScript(const std::vector<CrowdMember>& crowd, const std::string& title = "kine crowd");
// The same text into `out`, one character at a time: memory for one character's keys, however
// large the crowd.
void writeCrowdMaxScript(std::ostream& out, const std::vector<CrowdMember>& crowd, const std::string& title = "kine crowd");

}  // namespace kine::formats
