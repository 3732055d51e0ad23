// Loading a glTF/GLB into a tinygltf model the way every kine reader does: the bytes through
// the project's file reader (regular files, size cap), external URIs kept inside the file's
// folder, one-line errors as InputError "file: expected a glTF 2.0 file, found ...". Internal
// to formats/ (tinygltf never appears in a public header: it is only declared here).
#pragma once

#include <string>

#include <glm/gtc/quaternion.hpp>
#include <glm/mat4x4.hpp>

namespace tinygltf {
class Model;
class Node;
}

namespace kine::formats::detail {

// `keep_image_bytes`: every decoded image (a data URI or a buffer view) keeps its encoded
// bytes as they are (tinygltf's Image::as_is), so that writing the model back loses nothing;
// otherwise images are not decoded at all. External image files are never read.
void loadGltfModel(const std::string& path, tinygltf::Model& model, bool keep_image_bytes = false);

// What loading does with the images tinygltf hands over (data URIs and buffer views):
// nothing, keep their encoded bytes (as above), or decode PNG and JPEG to 8-bit RGBA
// (Image::width, height, component 4, bits 8, image rows top first). An image that does not
// decode (another format, corrupt, over detail::kMaxImagePixels) is left empty, not an error:
// a renderer draws its material without it, as three.js does.
enum class GltfImages { kSkip, kKeepBytes, kDecodeRgba8 };
void loadGltfModel(const std::string& path, tinygltf::Model& model, GltfImages images);

// The file's folder, as loadGltfModel resolves external URIs against it.
std::string gltfFolder(const std::string& path);

// Node transforms as glTF composes them (T * R * S, column vectors), in double, the rotation
// normalised; and the rigid part of a world matrix as kine's skeleton takes it (translation
// kept, columns made orthonormal, x first). The reader and the character writer must agree on
// both, so both call these.
glm::dmat4 trsMatrix(const glm::dvec3& t, const glm::dquat& q, const glm::dvec3& s);
glm::dmat4 nodeMatrix(const tinygltf::Node& node);  // its matrix, or its TRS (missing parts: identity)
glm::dmat4 rigidPart(const glm::dmat4& m);

}  // namespace kine::formats::detail
