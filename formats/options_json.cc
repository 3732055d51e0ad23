#include "formats/options_json.h"

#include <functional>
#include <map>

#include <nlohmann/json.hpp>

#include "formats/detail/json_text.h"

namespace kine::formats {

namespace {

using detail::JsonNode;
using Setter = std::function<void(const JsonNode&)>;

std::string known(const std::map<std::string, Setter>& fields) {
  std::string names;
  for (const auto& [k, _] : fields) names += (names.empty() ? "" : ", ") + k;
  return names;
}

// Applies each member of the object to its setter; a member without one is an error.
void readObject(const JsonNode& object, const std::string& what, const std::map<std::string, Setter>& fields,
                detail::OptionFields& options, const std::string& prefix = "") {
  object.expectObject("a JSON object describing " + what);
  for (const std::string& key : object.keys()) {
    const JsonNode value = object[key];
    const auto f = fields.find(key);
    if (f == fields.end()) {
      throw InputError(value.keyWhere() + ": expected one of " + known(fields) + ", found " + detail::describeJson(key));
    }
    f->second(value);
    options.add(prefix + key, value);
  }
}

Setter number(float& out) {
  return [&out](const JsonNode& v) { out = v.real(); };
}
Setter integer(int& out) {
  return [&out](const JsonNode& v) { out = v.integer(); };
}
Setter boolean(bool& out) {
  return [&out](const JsonNode& v) { out = v.boolean(); };
}
Setter text(std::string& out) {
  return [&out](const JsonNode& v) { out = v.string(); };
}

// The JSON library's own exceptions should not get here; if one does, it is still bad input.
template <class Read>
auto guarded(const std::string& path, Read read) {
  try {
    return read();
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path + ": expected a valid file, found an error (" + detail::describeJson(e.what()) + ")");
  }
}

}  // namespace

BipedOptions readBipedJson(const std::string& path) {
  return guarded(path, [&] {
    const detail::JsonDocument document(path);
    detail::OptionFields options(document);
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
    readObject(document.root(), "a Biped character",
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

DoorSceneOptions readSceneJson(const std::string& path) {
  return guarded(path, [&] {
    const detail::JsonDocument document(path);
    detail::OptionFields options(document);
    DoorSceneOptions o;
    std::map<std::string, Setter> fields = {
        {"type",
         [](const JsonNode& v) {
           if (v.string() != "door") v.fail("\"door\"", v.describe());
         }},
        {"wall_distance", number(o.wall_distance)},
        {"wall_thickness", number(o.wall_thickness)},
        {"wall_width", number(o.wall_width)},
        {"wall_height", number(o.wall_height)},
        {"door_width", number(o.door_width)},
        {"door_height", number(o.door_height)},
        {"door_thickness", number(o.door_thickness)},
        {"door_clearance", number(o.door_clearance)},
        {"knob_height", number(o.knob_height)},
        {"knob_inset", number(o.knob_inset)},
        {"knob_size", number(o.knob_size)},
        {"hinge_on_left", boolean(o.hinge_on_left)},
        {"max_open_degrees", number(o.max_open_degrees)}};
    readObject(document.root(), "a door scene", fields, options, "door scene ");
    options.add("door scene", document.root());  // "door scene: expected the doorway to fit inside the wall"
    try {
      makeDoorScene(o);
    } catch (const std::invalid_argument& e) {
      options.rethrow(e);
    }
    return o;
  });
}

}  // namespace kine::formats
