// A character file users hand to `kine learn` and the batch: a Biped ({"height": 1.6,
// "spine_links": 3, ...}, the fields of BipedOptions), read through formats/json_input.h, so
// that errors name the file, line and column, the field, what was expected and what was
// found, on one line.
#pragma once

#include <string>

#include "formats/input_error.h"
#include "formats/json_input.h"
#include "kine/biped.h"

namespace kine::formats {

// A character file describes a person: its height is 0.5 to 3 m (validate() alone takes any
// height in (0, 3], for programs that build toy Bipeds). action.json's readers hold to it too.
inline constexpr double kMinCharacterHeightM = 0.5;
inline constexpr double kMaxCharacterHeightM = 3.0;

// Every field is optional (the defaults of BipedOptions); unknown fields, numbers a float
// cannot hold, whole numbers past an int and values outside the ranges of validate() are
// InputErrors.
BipedOptions readBipedJson(const std::string& path);
// The same object inside another JSON file (a batch manifest's "biped"): errors name that
// file and the field's way from its root ("characters[0].biped.height").
BipedOptions readBipedJson(const JsonDocument& document, const JsonNode& object);

}  // namespace kine::formats
