add_executable(kine_cli main.cc export_command.cc inspect_command.cc learn_command.cc learn_run.cc output_path.cc render_command.cc reproduce_command.cc retarget_command.cc rig_file.cc skeleton_command.cc)
set_target_properties(kine_cli PROPERTIES OUTPUT_NAME kine RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_compile_definitions(kine_cli PRIVATE KINE_VERSION="${PROJECT_VERSION}")
target_link_libraries(kine_cli PRIVATE kine::formats kine::kine CLI11::CLI11 kine_warnings)
