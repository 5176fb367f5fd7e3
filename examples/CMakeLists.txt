# Examples of the library's API: built with the project (MM_BUILD_EXAMPLES, on by default; ctest
# runs each), and, as a project of their own, against an installed multimorph through
# find_package (ctest's InstallAndFindPackage builds and runs them that way).
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  cmake_minimum_required(VERSION 3.24)
  project(multimorph_examples LANGUAGES CXX)
  find_package(multimorph REQUIRED)
endif()

foreach(example compatible_blend animate_export contact_sheet)
  add_executable(example_${example} ${example}.cpp)
  target_compile_features(example_${example} PRIVATE cxx_std_20)
  target_link_libraries(example_${example} PRIVATE multimorph::multimorph)
endforeach()
