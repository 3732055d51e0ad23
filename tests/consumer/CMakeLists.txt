# A user's project that finds an installed kine with find_package(kine CONFIG): the README's
# "Use kine from C++" program.
cmake_minimum_required(VERSION 3.21)
project(kine_consumer LANGUAGES CXX)
find_package(kine CONFIG REQUIRED)
add_executable(hips_at_frame_10 main.cc)
target_link_libraries(hips_at_frame_10 PRIVATE kine::kine kine::formats)
