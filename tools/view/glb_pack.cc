#include "tools/view/glb_pack.h"

#include <cstdint>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "formats/gltf.h"
#include "formats/input_error.h"
#include "formats/input_file.h"
#include "formats/json_input.h"

namespace kine::cli::view {

namespace {
using nlohmann::json;

constexpr std::uint32_t kGlbMagic = 0x46546C67, kJsonChunk = 0x4E4F534A, kBinChunk = 0x004E4942;

std::uint32_t readU32(const std::string& s, std::size_t at) {
  return static_cast<std::uint32_t>(static_cast<unsigned char>(s[at])) | static_cast<std::uint32_t>(static_cast<unsigned char>(s[at + 1])) << 8 |
         static_cast<std::uint32_t>(static_cast<unsigned char>(s[at + 2])) << 16 |
         static_cast<std::uint32_t>(static_cast<unsigned char>(s[at + 3])) << 24;
}

void appendU32(std::string& s, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) s += static_cast<char>((v >> (8 * i)) & 0xff);
}

bool isDataUri(const std::string& uri) { return uri.rfind("data:", 0) == 0; }

// The bytes of a base64 data URI ("data:...;base64,...").
std::string dataUriBytes(const std::string& path, const std::string& uri) {
  const std::size_t comma = uri.find(',');
  if (comma == std::string::npos || uri.substr(0, comma).find(";base64") == std::string::npos) {
    throw formats::InputError(path + ": expected a base64 data URI, found '" + formats::printable(uri.substr(0, 40)) + "'");
  }
  std::string out;
  std::uint32_t acc = 0;
  int bits = 0;
  for (std::size_t i = comma + 1; i < uri.size(); ++i) {
    const char c = uri[i];
    int v = -1;
    if (c >= 'A' && c <= 'Z') v = c - 'A';
    else if (c >= 'a' && c <= 'z') v = c - 'a' + 26;
    else if (c >= '0' && c <= '9') v = c - '0' + 52;
    else if (c == '+' || c == '-') v = 62;
    else if (c == '/' || c == '_') v = 63;
    else if (c == '=') break;
    else throw formats::InputError(path + ": expected base64 in a data URI, found '" + formats::printable(std::string(1, c)) + "'");
    acc = (acc << 6) | static_cast<std::uint32_t>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out += static_cast<char>((acc >> bits) & 0xff);
    }
  }
  return out;
}

void padTo(std::string& s, std::size_t multiple, char fill) {
  while (s.size() % multiple != 0) s += fill;
}
}  // namespace

bool looksLikeGlb(const std::string& bytes) {
  return bytes.size() >= 20 && readU32(bytes, 0) == kGlbMagic && readU32(bytes, 4) == 2 && readU32(bytes, 8) == bytes.size();
}

namespace {
std::string packDocument(const std::string& path, json& doc) {
  if (!doc.is_object()) throw formats::InputError(path + ": expected a glTF JSON object, found another JSON value");
  std::string bin;
  std::vector<std::size_t> starts;
  if (doc.contains("buffers")) {
    std::size_t index = 0;
    for (const json& buffer : doc.at("buffers")) {
      const std::string uri = buffer.value("uri", std::string());
      if (uri.empty()) throw formats::InputError(path + ": expected every buffer of a .gltf to have a uri, found one without");
      const std::string what = "buffer " + std::to_string(index++) + "'s URI";
      std::string bytes = isDataUri(uri) ? dataUriBytes(path, uri) : formats::readGltfExternalFile(path, uri, what);
      const auto length = buffer.value("byteLength", std::uint64_t{0});
      if (bytes.size() < length) {
        throw formats::InputError(path + ": expected " + std::to_string(length) + " bytes in buffer '" + formats::printable(uri.substr(0, 60)) +
                                  "', found " + std::to_string(bytes.size()));
      }
      bytes.resize(length);
      padTo(bin, 8, '\0');
      starts.push_back(bin.size());
      bin += bytes;
    }
  }
  if (doc.contains("bufferViews")) {
    for (json& view : doc.at("bufferViews")) {
      const auto buffer = view.value("buffer", std::size_t{0});
      if (buffer >= starts.size()) throw formats::InputError(path + ": expected a buffer view's buffer to exist, found " + std::to_string(buffer));
      view["byteOffset"] = starts[buffer] + view.value("byteOffset", std::size_t{0});
      view["buffer"] = 0;
    }
  }
  if (doc.contains("images")) {
    std::size_t index = 0;
    for (json& image : doc.at("images")) {
      const std::string uri = image.value("uri", std::string());
      const std::string what = "image " + std::to_string(index++) + "'s URI";
      if (uri.empty() || isDataUri(uri)) continue;
      // The rule of buffers, and the bytes must be the image they claim to be: a PNG or JPEG
      // that decodes, whose type (not the name's extension) the page is told.
      const std::string bytes = formats::readGltfExternalFile(path, uri, what);
      const std::string type = formats::decodableImageType(bytes);
      if (type.empty()) {
        throw formats::InputError(path + ": expected " + what + " '" + formats::printable(uri.substr(0, 200)) +
                                  "' to name a PNG or JPEG image that decodes, found a file of " + std::to_string(bytes.size()) +
                                  " bytes that is not one");
      }
      padTo(bin, 8, '\0');
      json view = {{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", bytes.size()}};
      bin += bytes;
      if (!doc.contains("bufferViews")) doc["bufferViews"] = json::array();
      doc["bufferViews"].push_back(view);
      image.erase("uri");
      image["bufferView"] = doc["bufferViews"].size() - 1;
      image["mimeType"] = type;
    }
  }
  if (bin.empty()) {
    doc.erase("buffers");
  } else {
    doc["buffers"] = json::array({json{{"byteLength", bin.size()}}});
  }
  std::string text = doc.dump(-1, ' ', false, json::error_handler_t::replace);
  padTo(text, 4, ' ');
  padTo(bin, 4, '\0');
  std::string glb;
  appendU32(glb, kGlbMagic);
  appendU32(glb, 2);
  appendU32(glb, static_cast<std::uint32_t>(12 + 8 + text.size() + (bin.empty() ? 0 : 8 + bin.size())));
  appendU32(glb, static_cast<std::uint32_t>(text.size()));
  appendU32(glb, kJsonChunk);
  glb += text;
  if (!bin.empty()) {
    appendU32(glb, static_cast<std::uint32_t>(bin.size()));
    appendU32(glb, kBinChunk);
    glb += bin;
  }
  return glb;
}
}  // namespace

std::string packGltfAsGlb(const std::string& path) {
  json doc = formats::parseJson(formats::readText(path), path);  // one that does not parse: file:line:column
  try {
    return packDocument(path, doc);
  } catch (const json::exception& e) {
    throw formats::InputError(path + ": expected glTF JSON, found an error: " + formats::printable(e.what()));
  }
}

}  // namespace kine::cli::view
