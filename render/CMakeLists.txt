# kine::render: pictures (camera, raster, filmstrip, the learning curve's plot, SVG and PNG).
# Above formats: it draws what formats read (a glTF's posed meshes) and keeps formats' text
# rules; cairo is private to it (only render/png.cc includes it).
add_library(kine_render
  camera.cc
  curve_plot.cc
  filmstrip.cc
  png.cc
  raster.cc
  scene_triangles.cc
  svg.cc
)
add_library(kine::render ALIAS kine_render)
set_target_properties(kine_render PROPERTIES EXPORT_NAME render OUTPUT_NAME kine_render)
target_include_directories(kine_render PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(kine_render PUBLIC kine_formats kine_learn kine_kine
  PRIVATE PkgConfig::CAIRO $<BUILD_INTERFACE:kine_warnings>)
# M_PI in png.cc.
target_compile_definitions(kine_render PRIVATE _USE_MATH_DEFINES)
