// A glTF's images: decoding an embedded PNG or JPEG to 8-bit RGBA (stb_image, PNG and JPEG
// only, with a cap on its pixels), for readers that sample textures. The rule for the files a
// .gltf names is formats/input_file.h's readGltfExternalFile; decodableImageType, defined
// here beside the decoder, is declared in formats/gltf.h.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace kine::formats::detail {

inline constexpr std::uint64_t kMaxImagePixels = std::uint64_t{1} << 26;  // 8192 x 8192

// False (and `rgba` empty) for bytes that are not a PNG or JPEG stb_image can decode, or an
// image of more than kMaxImagePixels; else rows top first, 4 bytes a pixel.
bool decodeImageRgba8(const unsigned char* bytes, int size, int& width, int& height, std::vector<unsigned char>& rgba);

}  // namespace kine::formats::detail
