// A glTF's JSON and the files it names packed into one GLB in memory, for the preview page:
// its buffers merged into the GLB's binary chunk, external images moved into buffer views,
// data URIs kept. The file must already have passed kine's glTF reader (formats::readGltf);
// every external file, buffer or image, is read here by formats::readGltfExternalFile's
// rule (a regular file inside the glTF's folder, reached through no symbolic link), and an
// external image must be a PNG or JPEG that decodes, so that no other file's bytes reach the page.
#pragma once

#include <string>

namespace kine::cli::view {

// Throws formats::InputError "PATH: expected X, found Y".
std::string packGltfAsGlb(const std::string& path);

// The 12-byte header check of a GLB: magic "glTF", version 2, length that of the bytes.
bool looksLikeGlb(const std::string& bytes);

}  // namespace kine::cli::view
