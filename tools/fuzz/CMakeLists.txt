# libFuzzer targets (make fuzz; docs/fuzzing.md). Configured with KINE_FUZZ=ON and clang:
# the libraries get -fsanitize=fuzzer-no-link,address,undefined from the top level, the
# targets here link libFuzzer's main with -fsanitize=fuzzer.
add_library(kine_fuzz_support STATIC fuzz_input.cc json_mutator.cc)
target_include_directories(kine_fuzz_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(kine_fuzz_support PUBLIC kine::formats nlohmann_json::nlohmann_json PRIVATE kine_warnings)

foreach(target bvh gltf action_json character_json scene_json)
  add_executable(fuzz_${target} ${target}_fuzz.cc)
  target_link_libraries(fuzz_${target} PRIVATE kine_fuzz_support kine::formats kine_warnings)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  set_target_properties(fuzz_${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
endforeach()

add_executable(kine_fuzz_embed_buffers embed_buffers.cc)
target_link_libraries(kine_fuzz_embed_buffers PRIVATE nlohmann_json::nlohmann_json kine_warnings)
set_target_properties(kine_fuzz_embed_buffers PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
