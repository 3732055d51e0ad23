// Helpers shared by the JSON readers: reading a file, turning byte offsets into
// "line:column", and parsing with errors that name the file and position.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace kine::formats::detail {

std::string readText(const std::string& path);                              // throws InputError
std::string position(const std::string& text, std::size_t offset);          // "line:column", 1-based
std::string keyPosition(const std::string& text, const std::string& key);   // where "key" is first written
nlohmann::json parseJson(const std::string& text, const std::string& path);  // throws InputError

}  // namespace kine::formats::detail
