# The library: multimorph::multimorph, a shared library compiled from every .cpp under
# src/multimorph/<stage>/ (the folder tree is the pipeline). Its exported symbols are the public
# API: mm::detail is local (multimorph.map). The same objects also make `multimorph_internal`, a
# static library for the tests and benchmarks that exercise detail units directly.
file(GLOB_RECURSE MM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/multimorph/*.cpp)
add_library(multimorph_objects OBJECT ${MM_SOURCES})
target_compile_features(multimorph_objects PUBLIC cxx_std_20)
target_include_directories(multimorph_objects SYSTEM PRIVATE ${STB_INCLUDE_DIR})
target_compile_options(multimorph_objects PRIVATE -Wall -Wextra)
target_compile_definitions(multimorph_objects PRIVATE MM_VERSION="${PROJECT_VERSION}")
set_target_properties(multimorph_objects PROPERTIES POSITION_INDEPENDENT_CODE ON)

# TinyGLTF before Assimp: Assimp pulls in Debian's libdraco, which exports its own, older copy of
# tinygltf's symbols; whichever library comes first in the lookup order serves tinygltf calls, and
# Draco's copy corrupts memory on our Model (found by fuzz_parse_set_glb).
set(MM_PRIVATE_LIBS TinyGLTF::TinyGLTF assimp::assimp nlohmann_json::nlohmann_json pugixml::pugixml
                    TBB::tbb embree SuiteSparse::CHOLMOD CGAL::CGAL PNG::PNG Threads::Threads)
function(mm_library_interface target)
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_features(${target} PUBLIC cxx_std_20)
  target_link_libraries(${target} PUBLIC Eigen3::Eigen PRIVATE ${MM_PRIVATE_LIBS})
endfunction()
mm_library_interface(multimorph_objects)

add_library(multimorph SHARED $<TARGET_OBJECTS:multimorph_objects>)
add_library(multimorph::multimorph ALIAS multimorph)
mm_library_interface(multimorph)
target_link_options(multimorph PRIVATE -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/multimorph.map)
set_target_properties(multimorph PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
                                            LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/multimorph.map)

add_library(multimorph_internal STATIC $<TARGET_OBJECTS:multimorph_objects>)
mm_library_interface(multimorph_internal)
