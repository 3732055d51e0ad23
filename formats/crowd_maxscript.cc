#include "formats/crowd_maxscript.h"

#include <ostream>
#include <sstream>
#include <stdexcept>

#include "formats/detail/maxscript_character.h"

namespace kine::formats {

std::string writeCrowdMaxScript(const std::vector<CrowdMember>& crowd, const std::string& title) {
  std::ostringstream text;
  writeCrowdMaxScript(text, crowd, title);
  if (text.fail()) throw std::runtime_error("MAXScript: out of memory while writing the crowd");
  return std::move(text).str();
}

void writeCrowdMaxScript(std::ostream& sink, const std::vector<CrowdMember>& crowd, const std::string& title) {
  checkCrowd(crowd);
  const int frames = crowdFrameCount(crowd);
  std::string out;
  detail::appendMaxHeader(out, title, crowd[0].clip->frameTime(), frames);
  out += "-- " + std::to_string(crowd.size()) + " Bipeds, each facing -Y (kine's +Z), clavicles on the top spine link, thighs on the pelvis.\n";
  for (std::size_t k = 0; k < crowd.size(); ++k) {
    const CrowdMember& c = crowd[k];
    MaxScriptOptions o;
    o.mode = MaxScriptMode::kBiped;
    o.biped = c.biped;
    detail::MaxPlacement placement;
    placement.place = glm::dvec3(c.place);
    placement.root_name = c.root_name;
    placement.frames = crowdKeyFrames(c, frames);
    placement.quiet = true;
    out += "-- character " + std::to_string(k + 1) + ": " + c.label + ", from frame " + std::to_string(c.offset_frames) + "\n";
    const detail::MaxCharacter character = detail::appendMaxCharacter(out, *c.skeleton, o, placement);
    detail::appendMaxKeys(out, *c.skeleton, *c.clip, character, placement);
    sink.write(out.data(), static_cast<std::streamsize>(out.size()));
    out.clear();
  }
  sink.write(out.data(), static_cast<std::streamsize>(out.size()));
}

}  // namespace kine::formats
