add_library(kine_kine
  biped.cc
  biped_names.cc
  clip_edit.cc
  body_measure.cc
  collision_world.cc
  contact.cc
  fk.cc
  ik.cc
  motion_clip.cc
  obb.cc
  obb_fit.cc
  obb_tree.cc
  retarget.cc
  rig_names.cc
  roles.cc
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
# Qhull (reentrant qhull_r, Debian's libqhull-dev) computes the convex hulls in obb_fit.cc.
# Installed, kine's static library names it by its plain library name, so that a consumer's
# find_package(kine) needs no Qhull package of its own.
find_package(Qhull CONFIG REQUIRED)
target_link_libraries(kine_kine PUBLIC glm::glm PRIVATE Eigen3::Eigen $<BUILD_INTERFACE:Qhull::qhull_r>
  $<INSTALL_INTERFACE:qhull_r> $<BUILD_INTERFACE:kine_warnings>)
