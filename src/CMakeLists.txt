# The library: one compiled target, multimorph::multimorph. Sources are every .cpp under
# src/multimorph/<stage>/ (the folder tree is the pipeline).
file(GLOB_RECURSE MM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/multimorph/*.cpp)
add_library(multimorph SHARED ${MM_SOURCES})
add_library(multimorph::multimorph ALIAS multimorph)
target_compile_features(multimorph PUBLIC cxx_std_20)
target_include_directories(multimorph PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(multimorph SYSTEM PRIVATE ${STB_INCLUDE_DIR})
# TinyGLTF before Assimp: Assimp pulls in Debian's libdraco, which exports its own, older copy of
# tinygltf's symbols; whichever library comes first in the lookup order serves tinygltf calls, and
# Draco's copy corrupts memory on our Model (found by fuzz_parse_set_glb).
target_link_libraries(multimorph
  PUBLIC Eigen3::Eigen
  PRIVATE TinyGLTF::TinyGLTF assimp::assimp nlohmann_json::nlohmann_json pugixml::pugixml
          TBB::tbb embree SuiteSparse::CHOLMOD CGAL::CGAL PNG::PNG Threads::Threads)
target_compile_options(multimorph PRIVATE -Wall -Wextra)
set_target_properties(multimorph PROPERTIES POSITION_INDEPENDENT_CODE ON VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
target_compile_definitions(multimorph PRIVATE MM_VERSION="${PROJECT_VERSION}")
