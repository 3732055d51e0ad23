#include "formats/detail/gltf_image.h"

#include <limits>

#include "formats/gltf.h"

// stb_image compiled into this file only (static functions), for PNG and JPEG from memory.
#define STB_IMAGE_STATIC
#define STB_IMAGE_IMPLEMENTATION
#define STBI_ONLY_PNG
#define STBI_ONLY_JPEG
#define STBI_NO_STDIO
#define STBI_NO_HDR
#define STBI_NO_LINEAR
#define STBI_MAX_DIMENSIONS 16384
#include <stb_image.h>

namespace kine::formats::detail {

bool decodeImageRgba8(const unsigned char* bytes, int size, int& width, int& height, std::vector<unsigned char>& rgba) {
  rgba.clear();
  width = height = 0;
  if (!bytes || size <= 0) return false;
  int w = 0, h = 0, channels = 0;
  if (!stbi_info_from_memory(bytes, size, &w, &h, &channels)) return false;
  if (w <= 0 || h <= 0 || static_cast<std::uint64_t>(w) * static_cast<std::uint64_t>(h) > kMaxImagePixels) return false;
  unsigned char* pixels = stbi_load_from_memory(bytes, size, &w, &h, &channels, 4);
  if (!pixels) return false;
  if (w > 0 && h > 0 && static_cast<std::uint64_t>(w) * static_cast<std::uint64_t>(h) <= kMaxImagePixels) {
    rgba.assign(pixels, pixels + static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 4);
    width = w;
    height = h;
  }
  stbi_image_free(pixels);
  return !rgba.empty();
}

}  // namespace kine::formats::detail

namespace kine::formats {

std::string decodableImageType(const std::string& bytes) {
  static const std::string kPng("\x89PNG\r\n\x1a\n", 8), kJpeg("\xff\xd8\xff", 3);
  const bool png = bytes.compare(0, kPng.size(), kPng) == 0, jpeg = bytes.compare(0, kJpeg.size(), kJpeg) == 0;
  if ((!png && !jpeg) || bytes.size() > static_cast<std::size_t>(std::numeric_limits<int>::max())) return "";
  int w = 0, h = 0;
  std::vector<unsigned char> rgba;
  if (!detail::decodeImageRgba8(reinterpret_cast<const unsigned char*>(bytes.data()), static_cast<int>(bytes.size()), w, h, rgba)) return "";
  return png ? "image/png" : "image/jpeg";
}

}  // namespace kine::formats
