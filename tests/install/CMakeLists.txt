# A consumer project: proves that an installed multimorph works with find_package.
cmake_minimum_required(VERSION 3.24)
project(multimorph_consumer LANGUAGES CXX)
find_package(multimorph REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE multimorph::multimorph)
