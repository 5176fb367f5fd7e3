# Two GoogleTest executables: mm_tests, the library (one test file per library header), and
# mm_cli_tests, the command-line tool run as a real binary (the test files that include
# cli_runner.h). Both link multimorph_internal, the library's static twin, so that detail units
# can be tested directly. The sanitizer build (MM_SANITIZE) builds and runs the library's tests only: the
# tool is glue over the library, runs in the release build's tests, and its readers are fuzzed.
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
set(MM_CLI_TEST_SOURCES)
foreach(source ${MM_TEST_SOURCES})
  file(STRINGS ${source} runs_cli REGEX "#include \"cli_runner.h\"")
  if(runs_cli)
    list(APPEND MM_CLI_TEST_SOURCES ${source})
  endif()
endforeach()
list(REMOVE_ITEM MM_TEST_SOURCES ${MM_CLI_TEST_SOURCES})

function(mm_test_executable name)
  add_executable(${name} ${ARGN})
  # CHOLMOD: a test switches the substitution (param/detail/supernodal_solve.h) to its plain loops.
  target_link_libraries(${name} PRIVATE multimorph_internal mm_truth GTest::gtest GTest::gtest_main nlohmann_json::nlohmann_json
                                        SuiteSparse::CHOLMOD)
  target_compile_definitions(${name} PRIVATE
    MM_CGAL_DATA_DIR="${MM_CGAL_DATA_DIR}"
    MM_ASSIMP_MODELS_DIR="/usr/share/assimp/models"
    MM_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

mm_test_executable(mm_tests ${MM_TEST_SOURCES})
if(MM_SANITIZE)
  return()
endif()
mm_test_executable(mm_cli_tests ${MM_CLI_TEST_SOURCES})
target_compile_definitions(mm_cli_tests PRIVATE MM_CLI_PATH="$<TARGET_FILE:multimorph_cli>")
add_dependencies(mm_cli_tests multimorph_cli)

# The exported CMake package works for another project.
add_test(NAME InstallAndFindPackage
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/install
                 -DEXAMPLES_DIR=${PROJECT_SOURCE_DIR}/examples
                 -DWORK_DIR=${CMAKE_BINARY_DIR}/install-test -P ${CMAKE_CURRENT_SOURCE_DIR}/install/check_install.cmake)
set_tests_properties(InstallAndFindPackage PROPERTIES TIMEOUT 300)

# The shared library exports no mm::detail symbol (the tests above link the static multimorph_internal).
add_test(NAME SharedLibraryExportsNoDetail
         COMMAND ${CMAKE_COMMAND} -DLIBRARY=$<TARGET_FILE:multimorph> -P ${CMAKE_CURRENT_SOURCE_DIR}/install/check_exports.cmake)

# The API examples (examples/), each run as a test in a scratch folder.
foreach(example compatible_blend animate_export contact_sheet)
  if(TARGET example_${example})
    add_test(NAME Example.${example} COMMAND example_${example} ${CMAKE_BINARY_DIR}/examples-test/${example})
    set_tests_properties(Example.${example} PROPERTIES TIMEOUT 300 LABELS examples)
  endif()
endforeach()

# Real clients of the glTF files we export (tests/clients, installed by scripts/setup.sh): the
# Khronos glTF-Validator, three.js's GLTFLoader and Blender's importer.
#
# multimorph view (tests/viewer, label `viewer`): its server's security checks, its HTTP API
# (the exports equal the CLI's files), its answers under load, and the page in
# headless Chromium (ViewerPaths: its in-between table and rigid method against `blend`) (Debian's chromium and tools/viewer's playwright-core, from scripts/setup.sh).
# Each entry: test name, folder (its run.sh, and the label), what run.sh checks.
set(MM_SCRIPT_TESTS GltfValidator clients validator ThreeJsLoader clients threejs BlenderImport clients blender)
list(APPEND MM_SCRIPT_TESTS ViewerSecurity viewer security ViewerApi viewer api ViewerLoad viewer load ViewerBrowser viewer browser
     ViewerPaths viewer paths)
while(MM_SCRIPT_TESTS)
  list(POP_FRONT MM_SCRIPT_TESTS test_name folder check)
  add_test(NAME ${test_name}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/run.sh ${check} $<TARGET_FILE:multimorph_cli>
                   ${CMAKE_BINARY_DIR}/${folder}-test/${check})
  set_tests_properties(${test_name} PROPERTIES TIMEOUT 180 LABELS ${folder})
endwhile()
