cmake_minimum_required(VERSION 3.21)
project(kine VERSION 0.1.0 LANGUAGES CXX)

# kine: learned character actions on a Biped-compatible skeleton (see README.md).
# Modules and their one-way dependencies: tools -> render -> formats -> learn -> kine.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(KINE_BUILD_TESTS "Build the GoogleTest suite" ${PROJECT_IS_TOP_LEVEL})
option(KINE_BUILD_TOOLS "Build the kine command line" ${PROJECT_IS_TOP_LEVEL})
option(KINE_BUILD_BENCH "Build the benchmarks in tools/bench" ${PROJECT_IS_TOP_LEVEL})
option(KINE_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(KINE_SANITIZE "Build the project's own targets with AddressSanitizer and UBSan (make sanitize)" OFF)
option(KINE_FUZZ "Build the libFuzzer targets in tools/fuzz (clang only; make fuzz)" OFF)

# Sanitizers apply to everything compiled from here down (our libraries, tools and tests);
# the Debian libraries we link against are not rebuilt. UBSan findings abort instead of
# printing and going on, so a test that trips one fails.
set(KINE_SANITIZE_FLAGS -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
if(KINE_SANITIZE)
  add_compile_options(${KINE_SANITIZE_FLAGS})
  add_link_options(-fsanitize=address,undefined)
endif()
if(KINE_FUZZ AND NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "KINE_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++-14, or use make fuzz")
endif()
if(KINE_FUZZ)
  # The libraries under test get coverage instrumentation and the sanitizers; the fuzz
  # targets themselves add -fsanitize=fuzzer (the one with main) in tools/fuzz.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(glm CONFIG REQUIRED)
find_package(Eigen3 3.3 CONFIG REQUIRED)
find_package(nlohmann_json 3 CONFIG REQUIRED)
find_package(OpenMesh CONFIG REQUIRED)
find_package(assimp CONFIG REQUIRED)  # formats/fbx.cc: FBX through Assimp's exporter
find_package(Threads REQUIRED)
# cairo draws the PNG pictures (render/png.cc, private to kine::render); Debian ships it with a pkg-config file.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)

# Warnings for the project's own targets only.
add_library(kine_warnings INTERFACE)
target_compile_options(kine_warnings INTERFACE -Wall -Wextra -Wpedantic
  $<$<BOOL:${KINE_WARNINGS_AS_ERRORS}>:-Werror>
  # GCC 12 reports std::string concatenation as overlapping memcpy at -O2 (GCC bug 105329).
  $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)

add_subdirectory(kine modules/kine)  # build/kine is the executable
add_subdirectory(learn modules/learn)
add_subdirectory(formats modules/formats)
add_subdirectory(render modules/render)

if(KINE_BUILD_TOOLS)
  find_package(CLI11 CONFIG REQUIRED)
  add_subdirectory(tools)
endif()

if(KINE_BUILD_TESTS)
  enable_testing()
  find_package(GTest CONFIG REQUIRED)
  add_subdirectory(tests)
endif()

if(KINE_BUILD_BENCH)
  find_package(benchmark CONFIG REQUIRED)
  find_package(fcl CONFIG REQUIRED)
  add_subdirectory(tools/bench)
endif()

if(KINE_FUZZ)
  add_subdirectory(tools/fuzz)
endif()

# An installed sanitized build needs its consumers to link the sanitizer runtimes too.
if(KINE_SANITIZE OR KINE_FUZZ)
  foreach(lib kine_kine kine_rig kine_mesh kine_learn kine_formats kine_render)
    target_link_options(${lib} INTERFACE $<INSTALL_INTERFACE:-fsanitize=address,undefined>)
  endforeach()
endif()

# Installation and find_package(kine CONFIG).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS kine_kine kine_rig kine_mesh kine_learn kine_formats kine_render EXPORT kineTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY kine learn formats render DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  FILES_MATCHING PATTERN "*.h" PATTERN "detail" EXCLUDE)
install(EXPORT kineTargets NAMESPACE kine:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/kine)
configure_package_config_file(cmake/kineConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/kineConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/kine)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/kineConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/kineConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/kineConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/kine)
if(KINE_BUILD_TOOLS)
  install(TARGETS kine_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
