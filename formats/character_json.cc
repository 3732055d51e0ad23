#include "formats/character_json.h"

#include <map>
#include <string>

#include "formats/detail/json_fields.h"
#include "formats/json_input.h"

namespace kine::formats {

using detail::guarded;
using detail::integer;
using detail::number;
using detail::readObject;
using detail::Setter;
using detail::text;

BipedOptions readBipedJson(const std::string& path) {
  return guarded(path, [&] {
    const JsonDocument document(path);
    return readBipedJson(document, document.root());
  });
}

BipedOptions readBipedJson(const JsonDocument& document, const JsonNode& object) {
  return guarded(document.path(), [&] {
    OptionFields options(document);
    BipedOptions o;
    std::string type = "biped";
    BipedProportions& p = o.proportions;
    const std::map<std::string, Setter> proportions = {
        {"shoulder_height", number(p.shoulder_height)}, {"chin_height", number(p.chin_height)},
        {"hip_height", number(p.hip_height)},           {"knee_height", number(p.knee_height)},
        {"ankle_height", number(p.ankle_height)},       {"upper_arm", number(p.upper_arm)},
        {"forearm", number(p.forearm)},                 {"hand", number(p.hand)},
        {"shoulder_width", number(p.shoulder_width)},   {"hip_width", number(p.hip_width)},
        {"foot_length", number(p.foot_length)}};
    readObject(object, "a Biped character",
               {{"type", [&](const JsonNode& v) {
                   type = v.string();
                   if (type != "biped") v.fail("\"biped\"", v.describe());
                 }},
                {"height", [&](const JsonNode& v) { o.height = v.real(kMinCharacterHeightM, kMaxCharacterHeightM, "metres"); }},
                {"spine_links", integer(o.spine_links)},
                {"neck_links", integer(o.neck_links)},
                {"fingers", integer(o.fingers)},
                {"finger_links", integer(o.finger_links)},
                {"toes", integer(o.toes)},
                {"toe_links", integer(o.toe_links)},
                {"root_name", text(o.root_name)},
                {"proportions", [&](const JsonNode& v) {
                   readObject(v, "fractions of the height (shoulder_height, hip_height, upper_arm, ...)", proportions, options,
                              "proportions.");
                 }}},
               options);
    try {
      validate(o);
    } catch (const std::invalid_argument& e) {
      options.rethrow(e);
    }
    return o;
  });
}

}  // namespace kine::formats
