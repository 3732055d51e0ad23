# A user's project that finds an installed kine with find_package(kine CONFIG).
cmake_minimum_required(VERSION 3.21)
project(kine_consumer LANGUAGES CXX)
find_package(kine CONFIG REQUIRED)
add_executable(consumer main.cc)
target_link_libraries(consumer PRIVATE kine::kine kine::formats)
