#include "formats/options_json.h"

#include <functional>
#include <map>

#include <nlohmann/json.hpp>

#include "formats/detail/json_text.h"

namespace kine::formats {

namespace {

std::string typeName(const nlohmann::json& v) { return v.type_name(); }

using Setter = std::function<void(const nlohmann::json&, const std::string& where)>;

void readObject(const std::string& path, const std::string& what, const std::map<std::string, Setter>& fields) {
  const std::string text = detail::readText(path);
  const nlohmann::json j = detail::parseJson(text, path);
  if (!j.is_object()) throw InputError(path + ":1:1: expected a JSON object describing " + what + ", found " + typeName(j));
  std::string known;
  for (const auto& [k, _] : fields) known += (known.empty() ? "" : ", ") + k;
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string where = path + ":" + detail::keyPosition(text, it.key());
    const auto f = fields.find(it.key());
    if (f == fields.end()) throw InputError(where + ": expected one of " + known + ", found '" + it.key() + "'");
    f->second(it.value(), where);
  }
}

Setter number(float& out) {
  return [&out](const nlohmann::json& v, const std::string& where) {
    if (!v.is_number()) throw InputError(where + ": expected a number, found " + typeName(v));
    out = v.get<float>();
  };
}
Setter integer(int& out) {
  return [&out](const nlohmann::json& v, const std::string& where) {
    if (!v.is_number_integer()) throw InputError(where + ": expected an integer, found " + typeName(v));
    out = v.get<int>();
  };
}
Setter boolean(bool& out) {
  return [&out](const nlohmann::json& v, const std::string& where) {
    if (!v.is_boolean()) throw InputError(where + ": expected true or false, found " + typeName(v));
    out = v.get<bool>();
  };
}
Setter text(std::string& out) {
  return [&out](const nlohmann::json& v, const std::string& where) {
    if (!v.is_string()) throw InputError(where + ": expected a string, found " + typeName(v));
    out = v.get<std::string>();
  };
}

}  // namespace

BipedOptions readBipedJson(const std::string& path) {
  BipedOptions o;
  std::string type = "biped";
  readObject(path, "a Biped character",
             {{"type", text(type)},
              {"height", number(o.height)},
              {"spine_links", integer(o.spine_links)},
              {"neck_links", integer(o.neck_links)},
              {"fingers", integer(o.fingers)},
              {"finger_links", integer(o.finger_links)},
              {"toes", integer(o.toes)},
              {"toe_links", integer(o.toe_links)},
              {"root_name", text(o.root_name)},
              {"proportions", [&o, &path](const nlohmann::json& v, const std::string& where) {
                 if (!v.is_object()) throw InputError(where + ": expected an object of fractions of the height, found " + typeName(v));
                 BipedProportions& p = o.proportions;
                 const std::map<std::string, float*> fields = {
                     {"shoulder_height", &p.shoulder_height}, {"chin_height", &p.chin_height}, {"hip_height", &p.hip_height},
                     {"knee_height", &p.knee_height},         {"ankle_height", &p.ankle_height}, {"upper_arm", &p.upper_arm},
                     {"forearm", &p.forearm},                 {"hand", &p.hand},                 {"shoulder_width", &p.shoulder_width},
                     {"hip_width", &p.hip_width},             {"foot_length", &p.foot_length}};
                 for (auto it = v.begin(); it != v.end(); ++it) {
                   const auto f = fields.find(it.key());
                   if (f == fields.end()) throw InputError(where + ": expected a proportion (shoulder_height, hip_height, upper_arm, ...), found '" + it.key() + "'");
                   if (!it.value().is_number()) throw InputError(where + ": expected a number for '" + it.key() + "', found " + typeName(it.value()));
                   *f->second = it.value().get<float>();
                 }
                 (void)path;
               }}});
  if (type != "biped") throw InputError(path + ":" + "1:1: expected \"type\": \"biped\", found \"" + type + "\"");
  try {
    validate(o);
  } catch (const std::invalid_argument& e) {
    throw InputError(path + ": " + e.what());
  }
  return o;
}

DoorSceneOptions readSceneJson(const std::string& path) {
  DoorSceneOptions o;
  std::string type = "door";
  readObject(path, "a door scene",
             {{"type", text(type)},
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
              {"max_open_degrees", number(o.max_open_degrees)}});
  if (type != "door") throw InputError(path + ":1:1: expected \"type\": \"door\", found \"" + type + "\"");
  try {
    makeDoorScene(o);
  } catch (const std::invalid_argument& e) {
    throw InputError(path + ": " + e.what());
  }
  return o;
}

}  // namespace kine::formats
