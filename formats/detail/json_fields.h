// A JSON object read through a table of its fields: each member goes to its setter, a member
// without one is an InputError listing the fields there are, and every member read is added to
// the OptionFields its validator's messages land on. Shared by the character and scene readers.
#pragma once

#include <functional>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "formats/input_error.h"
#include "formats/json_input.h"

namespace kine::formats::detail {

using Setter = std::function<void(const JsonNode&)>;

// Applies each member of the object to its setter, adding it to `options` as prefix + key.
void readObject(const JsonNode& object, const std::string& what, const std::map<std::string, Setter>& fields,
                OptionFields& options, const std::string& prefix = "");

Setter number(float& out);
Setter integer(int& out);
Setter boolean(bool& out);
Setter text(std::string& out);

// The JSON library's own exceptions should not get here; if one does, it is still bad input.
template <class Read>
auto guarded(const std::string& path, Read read) {
  try {
    return read();
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path + ": expected a valid file, found an error (" + describeJson(e.what()) + ")");
  }
}

}  // namespace kine::formats::detail
