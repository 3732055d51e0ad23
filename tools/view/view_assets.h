// What kine view writes beside the model, built into the binary at build time by
// tools/view/build.mjs (esbuild): nothing is read or fetched when the command runs.
#pragma once

#include <string_view>

namespace kine::cli::view {

std::string_view pageScript();    // three.js, GLTFLoader, BVHLoader, OrbitControls and the page: one minified classic script
std::string_view threeLicense();  // three.js's LICENSE (MIT), written beside the page
std::string_view threeVersion();  // "0.187.0"

}  // namespace kine::cli::view
