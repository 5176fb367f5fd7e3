# One GoogleTest executable, one test file per library header; CLI tests run the real binary.
find_package(GTest REQUIRED)
include(GoogleTest)

# Real meshes from Debian packages (scripts/setup.sh): CGAL's data meshes ship as a tarball.
set(MM_CGAL_DATA_TARBALL /usr/share/doc/libcgal-dev/data.tar.gz)
set(MM_CGAL_DATA_DIR ${CMAKE_BINARY_DIR}/testdata/cgal/data/meshes)
if(EXISTS ${MM_CGAL_DATA_TARBALL} AND NOT EXISTS ${MM_CGAL_DATA_DIR})
  file(ARCHIVE_EXTRACT INPUT ${MM_CGAL_DATA_TARBALL} DESTINATION ${CMAKE_BINARY_DIR}/testdata/cgal
       PATTERNS "data/meshes/*")
endif()

file(GLOB MM_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(mm_tests ${MM_TEST_SOURCES})
target_link_libraries(mm_tests PRIVATE multimorph::multimorph GTest::gtest GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(mm_tests PRIVATE
  MM_CGAL_DATA_DIR="${MM_CGAL_DATA_DIR}"
  MM_ASSIMP_MODELS_DIR="/usr/share/assimp/models"
  MM_CLI_PATH="$<TARGET_FILE:multimorph_cli>")
add_dependencies(mm_tests multimorph_cli)
gtest_discover_tests(mm_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# The exported CMake package works for another project (not in sanitizer builds: the consumer
# is built without the sanitizer runtime).
if(NOT MM_SANITIZE)
add_test(NAME InstallAndFindPackage
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/install
                 -DWORK_DIR=${CMAKE_BINARY_DIR}/install-test -P ${CMAKE_CURRENT_SOURCE_DIR}/install/check_install.cmake)
set_tests_properties(InstallAndFindPackage PROPERTIES TIMEOUT 300)
endif()

# Real clients of the glTF files we export (tests/clients, installed by scripts/setup.sh): the
# Khronos glTF-Validator, three.js's GLTFLoader and Blender's importer. The sanitizer build skips
# Blender (seconds of startup, and it tests the same files as the release build).
#
# multimorph view (tests/viewer, label `viewer`): its server's security checks, and the page in
# headless Chromium (Debian's chromium and tools/viewer's playwright-core, from scripts/setup.sh).
# Each entry: test name, folder (its run.sh, and the label), what run.sh checks.
set(MM_SCRIPT_TESTS GltfValidator clients validator ThreeJsLoader clients threejs)
if(NOT MM_SANITIZE)
  list(APPEND MM_SCRIPT_TESTS BlenderImport clients blender)
endif()
list(APPEND MM_SCRIPT_TESTS ViewerSecurity viewer security ViewerBrowser viewer browser)
while(MM_SCRIPT_TESTS)
  list(POP_FRONT MM_SCRIPT_TESTS test_name folder check)
  add_test(NAME ${test_name}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/run.sh ${check} $<TARGET_FILE:multimorph_cli>
                   ${CMAKE_BINARY_DIR}/${folder}-test/${check})
  set_tests_properties(${test_name} PROPERTIES TIMEOUT 180 LABELS ${folder})
endwhile()
