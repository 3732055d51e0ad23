# kine view's page: tools/view/src and three.js bundled by esbuild into one minified classic
# script, generated into a C++ source at build time, so that the kine binary needs nothing at
# run time. The npm packages are pinned by tools/view/package-lock.json and installed by
# scripts/install-deps.sh (npm ci).
set(KINE_VIEW_DIR ${CMAKE_CURRENT_SOURCE_DIR}/view)
find_program(KINE_NODE node)
if(NOT KINE_NODE OR NOT EXISTS ${KINE_VIEW_DIR}/node_modules/esbuild/package.json OR NOT EXISTS ${KINE_VIEW_DIR}/node_modules/three/package.json)
  message(FATAL_ERROR "kine view needs Node.js and tools/view's npm packages: run scripts/install-deps.sh "
                      "(npm ci --prefix tools/view), or configure with -DKINE_BUILD_TOOLS=OFF")
endif()
file(GLOB KINE_VIEW_SOURCES CONFIGURE_DEPENDS ${KINE_VIEW_DIR}/src/*.js)
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/view_assets.cc ${CMAKE_CURRENT_BINARY_DIR}/view_bundle.js
  COMMAND ${KINE_NODE} ${KINE_VIEW_DIR}/build.mjs ${CMAKE_CURRENT_BINARY_DIR}/view_bundle.js ${CMAKE_CURRENT_BINARY_DIR}/view_assets.cc
  DEPENDS ${KINE_VIEW_SOURCES} ${KINE_VIEW_DIR}/build.mjs ${KINE_VIEW_DIR}/package-lock.json
  COMMENT "Bundling the kine view page (esbuild)"
  VERBATIM)

# The command line's parts that stand on their own, shared with the tests: a batch job's
# content hash and the progress line.
add_library(kine_tools_core STATIC batch_hash.cc progress_line.cc)
target_include_directories(kine_tools_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(kine_tools_core PRIVATE kine_warnings)

add_executable(kine_cli main.cc batch_command.cc batch_lock.cc batch_manifest.cc batch_memory.cc batch_merge.cc batch_run.cc character_file.cc convert_command.cc crowd_command.cc export_command.cc inspect_command.cc learn_command.cc learn_run.cc output_path.cc render_command.cc reproduce_command.cc retarget_command.cc rig_file.cc scene_command.cc skeleton_command.cc
  view_command.cc view/glb_pack.cc view/page.cc ${CMAKE_CURRENT_BINARY_DIR}/view_assets.cc)
set_target_properties(kine_cli PROPERTIES OUTPUT_NAME kine RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_compile_definitions(kine_cli PRIVATE KINE_VERSION="${PROJECT_VERSION}")
target_link_libraries(kine_cli PRIVATE kine_tools_core kine::render kine::formats kine::kine CLI11::CLI11 kine_warnings)
