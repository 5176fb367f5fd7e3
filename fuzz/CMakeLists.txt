# libFuzzer targets for every parser a file or a request reaches (-DMM_BUILD_FUZZERS=ON with
# clang; `cmake --preset fuzz`, then fuzz/run.sh SECONDS): one per native mesh reader and one for
# the Assimp path (read_mesh_from_memory), and one per other parser (parser_fuzzer.cpp: set files,
# settings, masks, CSV, landmarks, the viewer's blend request).
#
# They link `mm_fuzz_io`, a static copy of the io, anim, blend and core sources (all of core, so a
# new dependency on a core file cannot break only this build; the linker takes what is used),
# param/laplacian.cpp and param/detail/supernodal_solve.cpp (the rigid blend's solver) and
# the viewer's request parser, built with -fsanitize=fuzzer-no-link,address,undefined:
# the shared library and the other stages need no fuzzer flags and are not rebuilt (no top-level
# flags are needed).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "MM_BUILD_FUZZERS needs clang for libFuzzer (cmake --preset fuzz sets it)")
endif()

set(MM_SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g)

file(GLOB MM_FUZZ_IO_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/multimorph/io/*.cpp
     ${PROJECT_SOURCE_DIR}/src/multimorph/anim/*.cpp ${PROJECT_SOURCE_DIR}/src/multimorph/blend/*.cpp
     ${PROJECT_SOURCE_DIR}/src/multimorph/core/*.cpp)
add_library(mm_fuzz_io STATIC ${MM_FUZZ_IO_SOURCES} ${PROJECT_SOURCE_DIR}/apps/multimorph/view/api_requests.cpp
                              ${PROJECT_SOURCE_DIR}/src/multimorph/param/laplacian.cpp
                              ${PROJECT_SOURCE_DIR}/src/multimorph/param/detail/supernodal_solve.cpp)
target_compile_features(mm_fuzz_io PUBLIC cxx_std_20)
target_include_directories(mm_fuzz_io PUBLIC ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/apps/multimorph)
# TinyGLTF before Assimp, as src/CMakeLists.txt says why (Draco's copy of tinygltf).
target_link_libraries(mm_fuzz_io PUBLIC Eigen3::Eigen TinyGLTF::TinyGLTF assimp::assimp nlohmann_json::nlohmann_json
                                        pugixml::pugixml TBB::tbb SuiteSparse::CHOLMOD CGAL::CGAL)
target_compile_options(mm_fuzz_io PRIVATE ${MM_SANITIZERS} -fsanitize=fuzzer-no-link)

foreach(format obj ply off stl wrl ase assimp)
  set(target fuzz_read_${format})
  add_executable(${target} read_mesh_fuzzer.cpp)
  # The Assimp target passes no format: content detection, Assimp for everything not native.
  if(format STREQUAL "assimp")
    target_compile_definitions(${target} PRIVATE MM_FUZZ_FORMAT="")
  else()
    target_compile_definitions(${target} PRIVATE MM_FUZZ_FORMAT="${format}")
  endif()
  target_compile_options(${target} PRIVATE ${MM_SANITIZERS} -fsanitize=fuzzer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${target} PRIVATE mm_fuzz_io)
endforeach()

foreach(parser set_glb settings mask csv landmarks http_blend)
  set(target fuzz_parse_${parser})
  add_executable(${target} parser_fuzzer.cpp)
  target_compile_definitions(${target} PRIVATE MM_FUZZ_PARSER="${parser}")
  target_compile_options(${target} PRIVATE ${MM_SANITIZERS} -fsanitize=fuzzer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${target} PRIVATE mm_fuzz_io)
endforeach()
