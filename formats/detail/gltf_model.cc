#include "formats/detail/gltf_model.h"

#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#define TINYGLTF_USE_CPP14
#include <tiny_gltf.h>

#include "formats/detail/gltf_image.h"
#include "formats/input_error.h"
#include "formats/input_file.h"

namespace kine::formats::detail {

namespace {

namespace fs = std::filesystem;

// The external files tinygltf asks for (a .gltf's buffers; images are not loaded by it) go
// through readGltfExternalFile, the one rule for them: inside the glTF's folder, no symbolic
// link, regular, capped. tinygltf joins its base folder and the decoded URI; the URI is what
// follows the base folder. The first refusal is kept whole (it names the file and the URI).
struct UriGuard {
  std::string gltfPath;  // as given
  std::string base;      // the folder handed to tinygltf, ending in '/'
  const tinygltf::Model* model = nullptr;  // being filled: tinygltf reads buffer k while it holds k buffers
  std::string refusal;
};

bool underBase(const std::string& path, const UriGuard& g) { return path.size() > g.base.size() && path.compare(0, g.base.size(), g.base) == 0; }

// Every path under the base "exists", so that the read says why it is refused; tinygltf's
// fallback to the working folder ("./uri") is never taken.
bool guardedFileExists(const std::string& path, void* user) { return underBase(path, *static_cast<UriGuard*>(user)); }

std::string guardedExpand(const std::string& path, void*) { return path; }

bool guardedRead(std::vector<unsigned char>* out, std::string* err, const std::string& path, void* user) {
  auto* g = static_cast<UriGuard*>(user);
  try {
    if (!underBase(path, *g)) throw InputError(g->gltfPath + ": expected buffer " + std::to_string(g->model->buffers.size()) + "'s URI inside the glTF's folder, found '" + printable(path) + "'");
    const std::string bytes = readGltfExternalFile(g->gltfPath, path.substr(g->base.size()), "buffer " + std::to_string(g->model->buffers.size()) + "'s URI", UriForm::kDecoded);
    out->assign(bytes.begin(), bytes.end());
    return true;
  } catch (const std::exception& e) {
    if (g->refusal.empty()) g->refusal = e.what();
    if (err) *err = e.what();
    return false;
  }
}

bool refuseWrite(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
  if (err) *err = "writing is not allowed while reading";
  return false;
}

// One line from tinygltf's messages (they hold several, and end with blank lines).
std::string oneLine(std::string s) {
  for (char& c : s) {
    if (c == '\n' || c == '\r' || c == '\t') c = ' ';
  }
  std::string out;
  for (char c : s) {
    if (c == ' ' && (out.empty() || out.back() == ' ')) continue;
    out += c;
  }
  while (!out.empty() && out.back() == ' ') out.pop_back();
  // tinygltf quotes what it read: a short, escaped excerpt is enough to say where, and never
  // more of a file than that.
  constexpr std::size_t kMostQuoted = 200;
  if (out.size() > kMostQuoted) out = out.substr(0, kMostQuoted) + "...";
  return printable(out);
}

// Images decoded by tinygltf (data URIs, buffer views): keep the encoded bytes as they are.
bool keepImageBytes(tinygltf::Image* image, const int, std::string*, std::string*, int, int, const unsigned char* bytes, int size, void*) {
  image->image.assign(bytes, bytes + size);
  image->as_is = true;
  return true;
}

bool decodeImage(tinygltf::Image* image, const int, std::string*, std::string*, int, int, const unsigned char* bytes, int size, void*) {
  int w = 0, h = 0;
  if (decodeImageRgba8(bytes, size, w, h, image->image)) {
    image->width = w;
    image->height = h;
    image->component = 4;
    image->bits = 8;
    image->pixel_type = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
  } else {
    image->width = image->height = 0;
    image->image.clear();
  }
  return true;
}

bool skipImage(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int, void*) { return true; }

}  // namespace

std::string gltfFolder(const std::string& path) {
  std::error_code ec;
  return fs::weakly_canonical(fs::absolute(fs::path(path)).parent_path(), ec).string();
}

void loadGltfModel(const std::string& path, tinygltf::Model& m, bool keepImages) {
  loadGltfModel(path, m, keepImages ? GltfImages::kKeepBytes : GltfImages::kSkip);
}

void loadGltfModel(const std::string& path, tinygltf::Model& m, GltfImages images) {
  // The bytes through the project's reader (regular files only, size cap), then tinygltf.
  const std::string bytes = readText(path);
  if (bytes.size() > std::numeric_limits<unsigned int>::max()) throw InputError(path + ": expected a glTF under 4 GB, found " + std::to_string(bytes.size()) + " bytes");
  UriGuard guard;
  guard.gltfPath = path;
  guard.model = &m;
  guard.base = gltfFolder(path);
  if (guard.base.empty() || guard.base.back() != '/') guard.base += '/';
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(images == GltfImages::kKeepBytes ? keepImageBytes : images == GltfImages::kDecodeRgba8 ? decodeImage : skipImage, nullptr);
  loader.SetFsCallbacks(tinygltf::FsCallbacks{guardedFileExists, guardedExpand, guardedRead, refuseWrite, &guard});
  std::string err, warn;
  const bool glb = bytes.size() >= 4 && bytes.compare(0, 4, "glTF") == 0;
  const std::string base = guard.base;
  bool ok = false;
  try {
    ok = glb ? loader.LoadBinaryFromMemory(&m, &err, &warn, reinterpret_cast<const unsigned char*>(bytes.data()),
                                           static_cast<unsigned int>(bytes.size()), base)
             : loader.LoadASCIIFromString(&m, &err, &warn, bytes.data(), static_cast<unsigned int>(bytes.size()), base);
  } catch (const std::exception& e) {
    // tinygltf indexes some of the file's numbers with at() (a GLB buffer of length 0).
    throw InputError(path + ": expected a glTF 2.0 file, found one tinygltf could not read (" + oneLine(e.what()) + ")");
  }
  if (!ok) {
    if (!guard.refusal.empty()) throw InputError(guard.refusal);
    const std::string why = err.empty() ? std::string("one tinygltf could not read") : oneLine(err);
    throw InputError(path + ": expected a glTF 2.0 file, found " + why);
  }
}

glm::dmat4 trsMatrix(const glm::dvec3& t, const glm::dquat& q, const glm::dvec3& s) {
  const double n = glm::length(q);
  const glm::dmat3 r = glm::mat3_cast(n > 1e-12 ? q / n : glm::dquat(1, 0, 0, 0));
  glm::dmat4 m(1.0);
  for (int c = 0; c < 3; ++c) m[c] = glm::dvec4(r[c] * s[c], 0.0);
  m[3] = glm::dvec4(t, 1.0);
  return m;
}

glm::dmat4 nodeMatrix(const tinygltf::Node& n) {
  if (n.matrix.size() == 16) {
    glm::dmat4 m;
    for (int k = 0; k < 16; ++k) m[k / 4][k % 4] = n.matrix[k];
    return m;
  }
  const glm::dvec3 t = n.translation.size() == 3 ? glm::dvec3(n.translation[0], n.translation[1], n.translation[2]) : glm::dvec3(0.0);
  const glm::dquat q = n.rotation.size() == 4 ? glm::dquat(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]) : glm::dquat(1, 0, 0, 0);
  const glm::dvec3 s = n.scale.size() == 3 ? glm::dvec3(n.scale[0], n.scale[1], n.scale[2]) : glm::dvec3(1.0);
  return trsMatrix(t, q, s);
}

glm::dmat4 rigidPart(const glm::dmat4& m) {
  glm::dvec3 x(m[0]), y(m[1]);
  if (glm::length(x) < 1e-12) x = glm::dvec3(1, 0, 0);
  x = glm::normalize(x);
  y -= glm::dot(y, x) * x;
  if (glm::length(y) < 1e-12) y = std::fabs(x.y) < 0.9 ? glm::cross(glm::dvec3(0, 1, 0), x) : glm::cross(glm::dvec3(1, 0, 0), x);
  y = glm::normalize(y);
  const glm::dvec3 z = glm::cross(x, y);
  glm::dmat4 r(1.0);
  r[0] = glm::dvec4(x, 0);
  r[1] = glm::dvec4(y, 0);
  r[2] = glm::dvec4(z, 0);
  r[3] = m[3];
  return r;
}

}  // namespace kine::formats::detail
