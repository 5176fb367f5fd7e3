cmake_minimum_required(VERSION 3.24)
project(multimorph VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Multimorphing of closed triangle meshes")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(MM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(MM_BUILD_BENCHMARKS "Build the Google Benchmark programs in bench/" OFF)
option(MM_BUILD_FUZZERS "Build libFuzzer targets (needs clang)" OFF)
option(MM_BUILD_EXAMPLES "Build the API examples in examples/" ON)
option(MM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
# A sanitized extension cannot be loaded into a plain python: off under MM_SANITIZE.
include(CMakeDependentOption)
cmake_dependent_option(MM_BUILD_PYTHON "Build the multimorph Python module in python/ (pybind11, NumPy)" ON
                       "NOT MM_SANITIZE" OFF)
option(MM_BUILD_BLENDER_ADDON "Zip the Blender add-on in blender/ (tested when the Python module is built)" ON)

if(MM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

include(GNUInstallDirs)
include(cmake/Dependencies.cmake)

add_subdirectory(src)
add_subdirectory(apps/multimorph)
if(MM_BUILD_EXAMPLES AND NOT MM_SANITIZE)
  add_subdirectory(examples)
endif()

if(MM_BUILD_TESTS OR MM_BUILD_BENCHMARKS)
  add_subdirectory(tests/support)
endif()
if(MM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(MM_BUILD_PYTHON)  # after enable_testing: it registers the Python* tests
  add_subdirectory(python)
endif()
if(MM_BUILD_BLENDER_ADDON)  # after python: its tests load the module
  add_subdirectory(blender)
endif()
if(MM_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(MM_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

include(cmake/Install.cmake)
