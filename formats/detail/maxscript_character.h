// The pieces of a MAXScript that one character needs (its Biped or point helpers, its keys),
// shared by kine export's one character (formats/maxscript.h) and kine crowd's many
// (formats/crowd_maxscript.h). Internal to formats.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include "formats/maxscript.h"

namespace kine::formats::detail {

// Where and when a character plays. The defaults are kine export's one character.
struct MaxPlacement {
  glm::dvec3 place{0.0};                      // added to the character's world positions (ours, metres)
  std::string root_name;                      // the root renamed (and the joints' names that start with it); empty: as is
  std::vector<int> frames;                    // key g takes clip frame frames[g]; empty: key f is frame f
  std::string nodes_variable = "kineNodes";  // the MAXScript array of the character's nodes
  bool quiet = false;                         // no comment line after the biped's creation
};

struct MaxCharacter {
  std::vector<int> joints;      // the keyed joints, root first
  std::vector<glm::dmat3> rest;  // their bone frames at rest in Max's world (identity for points)
  bool biped = true;
};

// "-- title ...", units, frameRate and animationRange 0 to frames - 1.
void appendMaxHeader(std::string& out, const std::string& title, float frame_time, int frames);

// Creates the character (biped.createNew at its place, or point helpers) and the nodes array.
// Throws std::invalid_argument as writeMaxScript does.
MaxCharacter appendMaxCharacter(std::string& out, const Skeleton& skeleton, const MaxScriptOptions& options, const MaxPlacement& placement);

// "with animate on ( at time g ( ... ) ... )": the character's keys; `more` adds lines to each
// time's block (given the clip frame).
void appendMaxKeys(std::string& out, const Skeleton& skeleton, const MotionClip& clip, const MaxCharacter& character,
                   const MaxPlacement& placement, const std::function<void(std::string&, int)>& more = {});

}  // namespace kine::formats::detail
