add_library(kine_formats
  action_json.cc
  action_json_read.cc
  action_task.cc
  atomic_file.cc
  bvh_animation.cc
  bvh_read.cc
  bvh_write.cc
  character_json.cc
  crowd.cc
  crowd_gltf.cc
  crowd_maxscript.cc
  curve.cc
  detail/gltf_access.cc
  detail/gltf_anim.cc
  detail/gltf_image.cc
  detail/gltf_model.cc
  detail/gltf_rig_copy.cc
  detail/json_fields.cc
  detail/number_text.cc
  fbx.cc
  gltf.cc
  gltf_character.cc
  gltf_pose.cc
  gltf_read.cc
  input_file.cc
  interrupt_cleanup.cc
  json_input.cc
  mesh_read.cc
  motion_file.cc
  maxscript.cc
  scene_json.cc
  skeleton_json.cc
  text.cc
)
add_library(kine::formats ALIAS kine_formats)
set_target_properties(kine_formats PROPERTIES EXPORT_NAME formats OUTPUT_NAME kine_formats)
target_include_directories(kine_formats PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(kine_formats PUBLIC kine_learn kine_rig kine_mesh kine_kine nlohmann_json::nlohmann_json
  PRIVATE OpenMeshCore assimp::assimp Threads::Threads $<BUILD_INTERFACE:kine_warnings>)
# tinygltf is header-only and used inside gltf.cc only. Assimp (Debian's libassimp-dev) writes
# FBX inside fbx.cc only.
target_compile_definitions(kine_formats PRIVATE _USE_MATH_DEFINES)
# stb_image (Debian's libstb-dev, header only here): compiled into detail/gltf_image.cc alone
# (STB_IMAGE_STATIC), so nothing is linked and consumers of kine::formats need nothing.
find_path(KINE_STB_INCLUDE_DIR stb_image.h PATH_SUFFIXES stb REQUIRED)
target_include_directories(kine_formats SYSTEM PRIVATE $<BUILD_INTERFACE:${KINE_STB_INCLUDE_DIR}>)
