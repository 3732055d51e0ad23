// PNG bytes decoded by cairo, for tests that look at the pixels of a picture.
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include <cairo.h>
#include <glm/vec3.hpp>

namespace kine_test {

struct Image {
  int width = 0, height = 0;
  std::vector<unsigned char> rgb;  // sRGB bytes, row by row; empty when the bytes are not a PNG
  glm::vec3 at(int x, int y) const {
    const std::size_t i = (static_cast<std::size_t>(y) * width + x) * 3;
    return glm::vec3(rgb[i], rgb[i + 1], rgb[i + 2]) / 255.0f;
  }
};

namespace detail {
struct PngReader {
  const std::string* bytes;
  std::size_t at = 0;
};
inline cairo_status_t readPng(void* closure, unsigned char* data, unsigned int length) {
  auto* r = static_cast<PngReader*>(closure);
  if (r->at + length > r->bytes->size()) return CAIRO_STATUS_READ_ERROR;
  std::copy_n(r->bytes->data() + r->at, length, data);
  r->at += length;
  return CAIRO_STATUS_SUCCESS;
}
}  // namespace detail

// Alpha is dropped (our pictures are opaque; rsvg-convert's over a white background).
inline Image decodePng(const std::string& png) {
  detail::PngReader reader{&png};
  cairo_surface_t* s = cairo_image_surface_create_from_png_stream(detail::readPng, &reader);
  Image img;
  if (cairo_surface_status(s) == CAIRO_STATUS_SUCCESS) {
    img.width = cairo_image_surface_get_width(s);
    img.height = cairo_image_surface_get_height(s);
    const int stride = cairo_image_surface_get_stride(s);
    const unsigned char* data = cairo_image_surface_get_data(s);
    for (int y = 0; y < img.height; ++y) {
      for (int x = 0; x < img.width; ++x) {
        std::uint32_t px;
        std::memcpy(&px, data + y * stride + x * 4, 4);
        img.rgb.push_back(static_cast<unsigned char>(px >> 16));
        img.rgb.push_back(static_cast<unsigned char>(px >> 8));
        img.rgb.push_back(static_cast<unsigned char>(px));
      }
    }
  }
  cairo_surface_destroy(s);
  return img;
}

}  // namespace kine_test
