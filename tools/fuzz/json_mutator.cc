#include "tools/fuzz/json_mutator.h"

#include <algorithm>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace kine::fuzz {

namespace {

using Json = nlohmann::ordered_json;
using Rng = std::mt19937;

// GLB: a 12-byte header (magic "glTF", version 2, total length), then chunks of
// {uint32 length, uint32 type, data padded to 4 bytes}: JSON first, then an optional BIN.
constexpr std::uint32_t kGlbMagic = 0x46546C67;  // "glTF"
constexpr std::uint32_t kJsonChunk = 0x4E4F534A; // "JSON"
constexpr std::uint32_t kBinChunk = 0x004E4942;  // "BIN\0"

std::uint32_t readU32(const std::uint8_t* p) {
  std::uint32_t v;
  std::memcpy(&v, p, 4);
  return v;  // GLB is little-endian, as is every machine this runs on
}
void appendU32(std::string& out, std::uint32_t v) { out.append(reinterpret_cast<const char*>(&v), 4); }

struct Glb {
  std::string json;
  std::string bin;
  bool has_bin = false;
};

bool splitGlb(const std::uint8_t* data, std::size_t size, Glb& glb) {
  if (size < 20 || readU32(data) != kGlbMagic) return false;
  const std::uint32_t json_length = readU32(data + 12);
  if (readU32(data + 16) != kJsonChunk || json_length > size - 20) return false;
  glb.json.assign(reinterpret_cast<const char*>(data + 20), json_length);
  const std::size_t bin_at = 20 + json_length;
  if (bin_at + 8 <= size && readU32(data + bin_at + 4) == kBinChunk) {
    const std::uint32_t bin_length = std::min<std::size_t>(readU32(data + bin_at), size - bin_at - 8);
    glb.bin.assign(reinterpret_cast<const char*>(data + bin_at + 8), bin_length);
    glb.has_bin = true;
  }
  return true;
}

std::string packGlb(std::string json, std::string bin, bool has_bin) {
  while (json.size() % 4 != 0) json.push_back(' ');
  while (bin.size() % 4 != 0) bin.push_back('\0');
  std::string out;
  appendU32(out, kGlbMagic);
  appendU32(out, 2);
  appendU32(out, static_cast<std::uint32_t>(12 + 8 + json.size() + (has_bin ? 8 + bin.size() : 0)));
  appendU32(out, static_cast<std::uint32_t>(json.size()));
  appendU32(out, kJsonChunk);
  out += json;
  if (has_bin) {
    appendU32(out, static_cast<std::uint32_t>(bin.size()));
    appendU32(out, kBinChunk);
    out += bin;
  }
  return out;
}

void collect(Json& j, std::vector<Json*>& all) {
  all.push_back(&j);
  if (j.is_structured())
    for (auto& child : j) collect(child, all);
}

template <class T>
const T& pick(Rng& rng, const std::vector<T>& from) {
  return from[std::uniform_int_distribution<std::size_t>(0, from.size() - 1)(rng)];
}

// Strings that change what a glTF or kine reader does.
const std::vector<std::string> kInterestingStrings = {
    "", "LINEAR", "STEP", "CUBICSPLINE", "SCALAR", "VEC2", "VEC3", "VEC4", "MAT4", "translation", "rotation",
    "scale", "weights", "fk", "ik", "fk6", "biped", "door", "left", "right", "kine-action", "hinged", "sliding",
    "data:application/octet-stream;base64,AAAAAA==", "../../../../../../etc/hostname", "nonexistent.bin",
    "Bip01", "Bip01 L UpperArm"};

std::int64_t interestingInteger(Rng& rng, std::int64_t v) {
  // Neighbours wrap (unsigned arithmetic) rather than overflow.
  const auto wrap = [](std::uint64_t u) { return static_cast<std::int64_t>(u); };
  const std::uint64_t u = static_cast<std::uint64_t>(v);
  const std::vector<std::int64_t> choices = {wrap(u + 1), wrap(u - 1), 0, -1, 1, 2, wrap(u * 2), 5120, 5121, 5122, 5123,
                                             5125, 5126, std::numeric_limits<std::int32_t>::max(),
                                             std::int64_t{1} << 31, (std::int64_t{1} << 32) + 1,
                                             std::numeric_limits<std::int64_t>::max(), 1000000000};
  return pick(rng, choices);
}

double interestingNumber(Rng& rng, double v) {
  const std::vector<double> choices = {0.0, -0.0, -v, v * 1e6, v / 1e6, v + 1.0, 1e-320, 1e308, -1e308, 1e39, 0.5};
  return pick(rng, choices);
}

void mutateValue(Rng& rng, Json& root, std::vector<Json*>& all) {
  // Half the time an integer: in glTF nearly every integer is an index or a count, the
  // values a reader must check, and they are few among the document's floats and names.
  std::vector<Json*> ints;
  for (Json* x : all)
    if (x->is_number_integer()) ints.push_back(x);
  Json& v = !ints.empty() && std::uniform_int_distribution<int>(0, 1)(rng) == 0 ? *pick(rng, ints) : *pick(rng, all);
  const int how = std::uniform_int_distribution<int>(0, 9)(rng);
  if (how == 0) {  // a value from elsewhere in the document, often of the wrong type
    v = Json(*pick(rng, all));
    return;
  }
  if (how == 1) {
    v = nullptr;
    return;
  }
  if (v.is_number_integer() || v.is_number_unsigned()) {
    if (how < 5) {
      v = interestingInteger(rng, v.is_number_unsigned() ? static_cast<std::int64_t>(v.get<std::uint64_t>()) : v.get<std::int64_t>());
    } else {  // swap with another integer: an index pointing somewhere else
      std::swap(v, *pick(rng, ints));
    }
  } else if (v.is_number_float()) {
    v = interestingNumber(rng, v.get<double>());
  } else if (v.is_string()) {
    if (how < 6) {
      v = pick(rng, kInterestingStrings);
    } else {
      std::string s = v.get<std::string>();
      v = s.substr(0, std::uniform_int_distribution<std::size_t>(0, s.size())(rng));
    }
  } else if (v.is_boolean()) {
    v = !v.get<bool>();
  } else if (v.is_array()) {
    if (v.empty()) {
      v.push_back(how < 6 ? Json(0) : Json(Json::object()));
    } else if (how < 4) {  // shorten
      v.erase(v.begin() + static_cast<std::ptrdiff_t>(std::uniform_int_distribution<std::size_t>(0, v.size() - 1)(rng)));
    } else if (how < 7) {  // extend with a copy of one of its elements
      v.push_back(Json(v[std::uniform_int_distribution<std::size_t>(0, v.size() - 1)(rng)]));
    } else {  // swap two elements
      std::uniform_int_distribution<std::size_t> at(0, v.size() - 1);
      std::swap(v[at(rng)], v[at(rng)]);
    }
  } else if (v.is_object() && !v.empty()) {
    auto it = v.begin();
    std::advance(it, std::uniform_int_distribution<std::size_t>(0, v.size() - 1)(rng));
    if (how < 6) {
      v.erase(it.key());
    } else {  // the key given to another member's value
      auto from = v.begin();
      std::advance(from, std::uniform_int_distribution<std::size_t>(0, v.size() - 1)(rng));
      it.value() = Json(from.value());
    }
  }
  (void)root;
}

std::string mutateJsonText(Rng& rng, const std::string& text, bool& ok) {
  Json j = Json::parse(text, nullptr, /*allow_exceptions=*/false);
  ok = !j.is_discarded();
  if (!ok) return text;
  const int count = std::uniform_int_distribution<int>(1, 3)(rng);
  for (int i = 0; i < count; ++i) {
    std::vector<Json*> all;
    collect(j, all);
    mutateValue(rng, j, all);
  }
  // Truncated strings may end inside a UTF-8 sequence: replace rather than throw.
  return j.dump(-1, ' ', false, Json::error_handler_t::replace);
}

}  // namespace

std::size_t mutateJsonOrGlb(std::uint8_t* data, std::size_t size, std::size_t max_size, unsigned seed,
                            ByteMutator bytes) {
  Rng rng(seed);
  if (std::uniform_int_distribution<int>(0, 7)(rng) == 0) return bytes(data, size, max_size);
  std::string out;
  Glb glb;
  bool ok = false;
  if (splitGlb(data, size, glb)) {
    std::string json = glb.json;
    std::string bin = glb.bin;
    if (glb.has_bin && !bin.empty() && std::uniform_int_distribution<int>(0, 3)(rng) == 0) {
      // Change the binary chunk's contents (indices, NaNs, odd floats) and keep its length.
      bytes(reinterpret_cast<std::uint8_t*>(bin.data()), bin.size(), bin.size());
      ok = true;
    } else {
      json = mutateJsonText(rng, json, ok);
    }
    out = packGlb(json, bin, glb.has_bin);
  } else {
    out = mutateJsonText(rng, std::string(reinterpret_cast<const char*>(data), size), ok);
  }
  if (!ok || out.size() > max_size) return bytes(data, size, max_size);
  std::memcpy(data, out.data(), out.size());
  return out.size();
}

}  // namespace kine::fuzz
