# The core (kine::kine): skeleton, clip, FK, the two-bone IK kernel (on a chain of joint
# indices), OBBs, the collision world, contact rules, scenes and the Biped. It knows no rig
# conventions and no mesh processing.
add_library(kine_kine
  biped.cc
  collision_world.cc
  contact.cc
  fk.cc
  ik.cc
  motion_clip.cc
  obb.cc
  rotation.cc
  scene.cc
  skeleton.cc
)
add_library(kine::kine ALIAS kine_kine)
set_target_properties(kine_kine PROPERTIES EXPORT_NAME kine OUTPUT_NAME kine)
target_include_directories(kine_kine PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(kine_kine PUBLIC cxx_std_20)
target_link_libraries(kine_kine PUBLIC glm::glm PRIVATE Eigen3::Eigen $<BUILD_INTERFACE:kine_warnings>)

# Rigs (kine::rig): joint roles found on any rig, the Biped's and other tools' names, body
# measurement, retargeting by role and clip edits (mirror, trim, rename).
add_library(kine_rig
  rig/biped_names.cc
  rig/body_measure.cc
  rig/clip_edit.cc
  rig/retarget.cc
  rig/rig_names.cc
  rig/roles.cc
)
add_library(kine::rig ALIAS kine_rig)
set_target_properties(kine_rig PROPERTIES EXPORT_NAME rig OUTPUT_NAME kine_rig)
target_link_libraries(kine_rig PUBLIC kine_kine PRIVATE $<BUILD_INTERFACE:kine_warnings>)

# Meshes (kine::mesh): minimum-volume OBBs fitted to triangle meshes, their convex hulls and
# OBB trees. Qhull (reentrant qhull_r, Debian's libqhull-dev) computes the hulls in
# obb_fit.cc and is private to this library. Installed, the static library names it by its
# plain library name, so that a consumer's find_package(kine) needs no Qhull package of its own.
find_package(Qhull CONFIG REQUIRED)
add_library(kine_mesh
  mesh/obb_fit.cc
  mesh/obb_tree.cc
)
add_library(kine::mesh ALIAS kine_mesh)
set_target_properties(kine_mesh PROPERTIES EXPORT_NAME mesh OUTPUT_NAME kine_mesh)
target_link_libraries(kine_mesh PUBLIC kine_kine PRIVATE Eigen3::Eigen $<BUILD_INTERFACE:Qhull::qhull_r>
  $<INSTALL_INTERFACE:qhull_r> $<BUILD_INTERFACE:kine_warnings>)
