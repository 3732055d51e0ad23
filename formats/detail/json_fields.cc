#include "formats/detail/json_fields.h"

namespace kine::formats::detail {

namespace {

std::string known(const std::map<std::string, Setter>& fields) {
  std::string names;
  for (const auto& [k, _] : fields) names += (names.empty() ? "" : ", ") + k;
  return names;
}

}  // namespace

// Applies each member of the object to its setter; a member without one is an error.
void readObject(const JsonNode& object, const std::string& what, const std::map<std::string, Setter>& fields,
                OptionFields& options, const std::string& prefix) {
  object.expectObject("a JSON object describing " + what);
  for (const std::string& key : object.keys()) {
    const JsonNode value = object[key];
    const auto f = fields.find(key);
    if (f == fields.end()) {
      throw InputError(value.keyWhere() + ": expected one of " + known(fields) + ", found " + describeJson(key));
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

}  // namespace kine::formats::detail
