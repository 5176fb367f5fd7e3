# The command-line tool: a thin client of the library.
file(GLOB MM_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(multimorph_cli ${MM_CLI_SOURCES})
set_target_properties(multimorph_cli PROPERTIES OUTPUT_NAME multimorph RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(multimorph_cli PRIVATE multimorph::multimorph CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_options(multimorph_cli PRIVATE -Wall -Wextra)
target_compile_definitions(multimorph_cli PRIVATE MM_VERSION="${PROJECT_VERSION}")
include(view/viewer.cmake)  # multimorph view: the embedded browser viewer and its server
# The installed tool finds the installed library next to it.
set_target_properties(multimorph_cli PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
