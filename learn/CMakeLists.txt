add_library(kine_learn
  bake.cc
  body_grid.cc
  door_scene.cc
  door_task.cc
  grab_task.cc
  make_task.cc
  perform.cc
  task.cc
  exploration.cc
  q_table.cc
  recorded.cc
  state_memo.cc
  state_space.cc
  trainer.cc
)
add_library(kine::learn ALIAS kine_learn)
set_target_properties(kine_learn PROPERTIES EXPORT_NAME learn OUTPUT_NAME kine_learn)
target_include_directories(kine_learn PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(kine_learn PUBLIC kine_rig kine_kine PRIVATE $<BUILD_INTERFACE:kine_warnings>)
