// A glTF's images and the other files it names. Decoding an embedded PNG or JPEG to 8-bit RGBA
// (stb_image, PNG and JPEG only, with a cap on its pixels), for readers that sample textures;
// and the one rule for every external file a .gltf names (a buffer's .bin, an image): a
// regular file inside the glTF's folder, reached through no symbolic link, so that no bytes of
// another file are ever read in their place. Internal to formats/ and the kine tools.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace kine::formats::detail {

inline constexpr std::uint64_t kMaxImagePixels = std::uint64_t{1} << 26;  // 8192 x 8192

// False (and `rgba` empty) for bytes that are not a PNG or JPEG stb_image can decode, or an
// image of more than kMaxImagePixels; else rows top first, 4 bytes a pixel.
bool decodeImageRgba8(const unsigned char* bytes, int size, int& width, int& height, std::vector<unsigned char>& rgba);

// "image/png" or "image/jpeg" when `bytes` start with that format's signature and decode
// whole (decodeImageRgba8); empty otherwise.
std::string decodableImageType(const std::string& bytes);

// A relative URI's path as a file name: %XX decoded, as the glTF spec reads relative URIs.
std::string percentDecoded(const std::string& uri);

// The bytes of the file that `uri` (as written in the glTF at `gltf_path`: relative,
// percent-encoded) names. The rule, for buffers and images alike: no scheme, no absolute path,
// nothing outside the glTF's folder after `..` is resolved, no symbolic link at any part of
// the path inside that folder (each part is opened without following links, so nothing can be
// swapped in between a check and the read), a regular file at the end (never opened when it
// is a device or a FIFO), at most maxInputBytes(). The glTF's own folder is taken as given.
// Throws InputError "gltf_path: expected <what> 'uri' to name a regular file inside the
// glTF's folder, found ..."; `what` is "buffer 0's URI", "image 2's URI" and so on.
// `form` kDecoded: `uri` has been percent-decoded already (tinygltf's file callbacks get it so).
enum class UriForm { kPercentEncoded, kDecoded };
std::string readGltfExternalFile(const std::string& gltf_path, const std::string& uri, const std::string& what,
                                 UriForm form = UriForm::kPercentEncoded);

}  // namespace kine::formats::detail
