include(GoogleTest)

# A test executable that runs the kine binary: it knows where kine is (KINE_BINARY, built
# first), its version, the test data, Node.js and the glTF validator, links GoogleTest and
# nlohmann-json plus LIBS, and its tests run with TIMEOUT seconds each (ctest's default if none).
function(kine_cli_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE nlohmann_json::nlohmann_json GTest::gtest_main ${ARG_LIBS} kine_warnings)
  target_compile_definitions(${name} PRIVATE KINE_BINARY="$<TARGET_FILE:kine_cli>" KINE_VERSION="${PROJECT_VERSION}"
    KINE_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data" KINE_NODE="${KINE_NODE}"
    KINE_VALIDATOR="${PROJECT_SOURCE_DIR}/tools/gltf-validator")
  add_dependencies(${name} kine_cli)
  if(ARG_TIMEOUT)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${ARG_TIMEOUT})
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
  endif()
endfunction()


add_executable(kine_tests
  kine/biped_test.cc
  kine/collision_world_test.cc
  kine/contact_test.cc
  kine/fk_test.cc
  kine/ik_test.cc
  kine/motion_clip_test.cc
  kine/obb_test.cc
  kine/rotation_test.cc
  kine/scene_test.cc
  kine/skeleton_test.cc
  kine/mesh/obb_fit_test.cc
  kine/mesh/obb_tree_test.cc
  kine/rig/body_measure_test.cc
  kine/rig/clip_edit_test.cc
  kine/rig/roles_test.cc
)
# The collision tests take the door scene (learn/door_scene.h) as their fixture.
target_link_libraries(kine_tests PRIVATE kine::kine kine::rig kine::mesh kine::learn GTest::gtest_main kine_warnings)
gtest_discover_tests(kine_tests DISCOVERY_TIMEOUT 60)

add_executable(learn_tests
  learn/bake_test.cc
  learn/door_task_test.cc
  learn/door_task_two_arms_test.cc
  learn/exploration_test.cc
  learn/pulled_door_test.cc
  learn/grab_task_test.cc
  learn/make_task_test.cc
  learn/q_table_test.cc
  learn/recorded_test.cc
  learn/state_memo_test.cc
  learn/state_space_test.cc
  learn/trainer_test.cc
)
target_link_libraries(learn_tests PRIVATE kine::learn GTest::gtest_main kine_warnings)
gtest_discover_tests(learn_tests DISCOVERY_TIMEOUT 60)

# The door task's grid for every body, on the shipped scenes (read through kine::formats).
add_executable(body_grid_tests learn/body_grid_test.cc)
target_link_libraries(body_grid_tests PRIVATE kine::formats GTest::gtest_main kine_warnings)
target_compile_definitions(body_grid_tests PRIVATE KINE_SCENES="${PROJECT_SOURCE_DIR}/scenes")
gtest_discover_tests(body_grid_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

add_executable(formats_tests
  formats/action_json_test.cc
  formats/atomic_file_test.cc
  formats/bvh_test.cc
  formats/character_json_test.cc
  formats/crowd_test.cc
  formats/curve_test.cc
  formats/gltf_pose_test.cc
  formats/gltf_read_test.cc
  formats/gltf_test.cc
  formats/input_file_test.cc
  formats/json_input_test.cc
  formats/maxscript_test.cc
  formats/mesh_read_test.cc
  formats/scene_json_test.cc
  formats/skeleton_json_test.cc
  formats/text_test.cc
)
target_link_libraries(formats_tests PRIVATE kine::formats GTest::gtest_main kine_warnings)
target_compile_definitions(formats_tests PRIVATE KINE_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")

# Pictures: the camera and raster against worked values, the filmstrip and the curve's plot,
# their PNGs decoded back by cairo (tests/render/png_image.h).
add_executable(render_tests
  render/camera_test.cc
  render/curve_plot_test.cc
  render/filmstrip_test.cc
  render/raster_test.cc
  render/scene_triangles_test.cc
)
target_include_directories(render_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(render_tests PRIVATE kine::render PkgConfig::CAIRO GTest::gtest_main kine_warnings)
gtest_discover_tests(render_tests DISCOVERY_TIMEOUT 60)

# Independent readers of our files.
find_package(assimp CONFIG REQUIRED)
add_executable(reader_tests formats/assimp_test.cc formats/gltf_character_test.cc formats/retarget_test.cc formats/world_fixtures_test.cc)
target_include_directories(reader_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(reader_tests PRIVATE kine::formats assimp::assimp GTest::gtest_main kine_warnings)
target_compile_definitions(reader_tests PRIVATE KINE_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
gtest_discover_tests(reader_tests DISCOVERY_TIMEOUT 60)
gtest_discover_tests(formats_tests DISCOVERY_TIMEOUT 60)

# Fuzz findings (tests/data/regress/<reader>/, tools/fuzz): each file must be read or
# rejected with InputError/std::invalid_argument. A new finding that a reader cannot yet
# handle may be registered DISABLED (labelled known-crash) by naming it in KINE_REGRESS_KNOWN
# below, so the suite stays green until it is fixed; run one with
# build/tests/regress_tests --gtest_filter='*NAME*'. Discovery runs at ctest time (PRE_TEST), so a new
# file in tests/data/regress is picked up without a rebuild.
# Every finding so far is fixed: none is left to the known-crash list.
set(KINE_REGRESS_KNOWN)
add_executable(regress_tests formats/regress_test.cc)
target_link_libraries(regress_tests PRIVATE kine::formats GTest::gtest_main kine_warnings)
target_compile_definitions(regress_tests PRIVATE KINE_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
list(JOIN KINE_REGRESS_KNOWN ":" regress_known_filter)
if(regress_known_filter)
  gtest_discover_tests(regress_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60 TEST_LIST regress_tests_checked
    TEST_FILTER "-${regress_known_filter}" PROPERTIES TIMEOUT 120)
  gtest_discover_tests(regress_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60 TEST_LIST regress_tests_known
    TEST_FILTER "${regress_known_filter}" PROPERTIES DISABLED TRUE LABELS known-crash)
else()
  gtest_discover_tests(regress_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
endif()

if(KINE_BUILD_TOOLS)
  kine_cli_test(tools_tests SOURCES tools/cli_test.cc tools/progress_line_test.cc LIBS kine_tools_core)
  kine_cli_test(rig_cli_tests SOURCES tools/rig_cli_test.cc tools/character_cli_test.cc tools/foreign_rig_cli_test.cc)
endif()

if(KINE_BUILD_TOOLS)
  kine_cli_test(scene_cli_tests SOURCES tools/scene_cli_test.cc TIMEOUT 120)
  kine_cli_test(render_cli_tests SOURCES tools/render_cli_test.cc LIBS glm::glm PkgConfig::CAIRO)
endif()

# find_package(kine CONFIG) after cmake --install, from a separate project.
add_test(NAME Install.FindPackageConsumerBuildsAndRuns
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${KINE_NODE})
set_tests_properties(Install.FindPackageConsumerBuildsAndRuns PROPERTIES TIMEOUT 300)

if(KINE_BUILD_TOOLS)
  # The Khronos glTF-Validator (installed by scripts/install-deps.sh) on every glTF we write.
  add_test(NAME GltfValidator.EveryControlsGltfAndGlbHaveNoErrorsOrWarnings
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/gltf_validator_test.sh $<TARGET_FILE:kine_cli>
            ${PROJECT_SOURCE_DIR}/tools/gltf-validator)
  set_tests_properties(GltfValidator.EveryControlsGltfAndGlbHaveNoErrorsOrWarnings PROPERTIES TIMEOUT 300)
  # The same validator on the user's character before and after an action is written into it.
  add_test(NAME GltfValidator.CharacterKeepsNoErrorsAndGainsNoWarnings
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/gltf_character_validator_test.sh $<TARGET_FILE:kine_cli>
            ${PROJECT_SOURCE_DIR}/tools/gltf-validator ${CMAKE_CURRENT_SOURCE_DIR}/data)
  set_tests_properties(GltfValidator.CharacterKeepsNoErrorsAndGainsNoWarnings PROPERTIES TIMEOUT 300)
  # kine view's pages in Debian's Chromium (headless, driven by playwright-core from tools/view), opened
  # from file:// and from a static server; the screenshots stay in build/tests/view-screenshots.
  add_test(NAME View.PagesPlayInChromiumFromFileAndServer
    COMMAND ${KINE_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/view_browser_test.mjs $<TARGET_FILE:kine_cli>
            ${PROJECT_SOURCE_DIR}/tools/view ${CMAKE_CURRENT_SOURCE_DIR}/data ${CMAKE_CURRENT_BINARY_DIR}/view-screenshots)
  set_tests_properties(View.PagesPlayInChromiumFromFileAndServer PROPERTIES TIMEOUT 300)
endif()

if(KINE_BUILD_TOOLS AND KINE_NODE)
  # kine retarget beside three.js's SkeletonUtils.retargetClip, Blender's walk onto Blender's
  # Mixamo character, both read by three.js in node: kine's promises checked, the README's table
  # printed. Exit 77 (skipped) when three.js is not installed (npm ci --prefix tools/view).
  add_test(NAME Foreign.RetargetBesideThreeJsRetargetClip
    COMMAND ${KINE_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/data/foreign/compare_retarget.mjs $<TARGET_FILE:kine_cli>)
  set_tests_properties(Foreign.RetargetBesideThreeJsRetargetClip PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)
endif()

# The generator of the rigs in tests/data (run by hand; its output is committed).
add_executable(kine_make_fixtures data/make_fixtures.cc)
target_link_libraries(kine_make_fixtures PRIVATE kine::formats kine_warnings)

if(KINE_BUILD_TOOLS)
  # kine convert, checked with Assimp (independent reader) and the Khronos validator.
  kine_cli_test(convert_cli_tests SOURCES tools/convert_cli_test.cc LIBS assimp::assimp glm::glm TIMEOUT 120)
endif()

if(KINE_BUILD_TOOLS)
  # kine convert to FBX, read back by Assimp and (when it is on PATH) Blender.
  kine_cli_test(convert_fbx_tests SOURCES tools/convert_fbx_test.cc LIBS assimp::assimp glm::glm TIMEOUT 180)
endif()

if(KINE_BUILD_TOOLS)
  # kine batch: manifests, the thread pool, idempotent reruns, and a real single-node Slurm
  # (started by the test in a temporary folder; skipped only where its daemons cannot start).
  kine_cli_test(batch_cli_tests SOURCES tools/batch_cli_test.cc LIBS kine_tools_core TIMEOUT 600)
endif()

if(KINE_BUILD_TOOLS)
  # kine view of hostile .gltf files: links, files outside the folder, images that are not images.
  kine_cli_test(view_cli_tests SOURCES tools/view_cli_test.cc TIMEOUT 120)
  target_include_directories(view_cli_tests SYSTEM PRIVATE ${KINE_STB_INCLUDE_DIR})
endif()

if(KINE_BUILD_TOOLS)
  # kine batch merge and kine crowd: the library's index, the crowd read back by Assimp against
  # each variant exported alone, the Khronos validator, and bad input.
  kine_cli_test(crowd_cli_tests SOURCES tools/crowd_cli_test.cc LIBS assimp::assimp glm::glm kine_tools_core TIMEOUT 300)
endif()
