// Loading a glTF/GLB into a tinygltf model the way every kine reader does: the bytes through
// the project's file reader (regular files, size cap), external URIs kept inside the file's
// folder, one-line errors as InputError "file: expected a glTF 2.0 file, found ...". Internal
// to formats/ (tinygltf never appears in a public header: it is only declared here).
#pragma once

#include <string>

namespace tinygltf {
class Model;
}

namespace kine::formats::detail {

// `keep_image_bytes`: every decoded image (a data URI or a buffer view) keeps its encoded
// bytes as they are (tinygltf's Image::as_is), so that writing the model back loses nothing;
// otherwise images are not decoded at all. External image files are never read.
void loadGltfModel(const std::string& path, tinygltf::Model& model, bool keep_image_bytes = false);

// The file's folder, as loadGltfModel resolves external URIs against it.
std::string gltfFolder(const std::string& path);

}  // namespace kine::formats::detail
