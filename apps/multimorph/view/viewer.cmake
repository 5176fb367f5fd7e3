# The browser viewer of `multimorph view` (included by apps/multimorph/CMakeLists.txt, so its
# custom commands live in the CLI's directory): the page in web/ is bundled with three.js by
# esbuild (tools/viewer/node_modules, installed by scripts/setup.sh; the build needs no network)
# and embedded into the binary, served by cpp-httplib on loopback.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CPP_HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)

set(MM_WEB_DIR ${PROJECT_SOURCE_DIR}/web)
set(MM_ESBUILD ${PROJECT_SOURCE_DIR}/tools/viewer/node_modules/.bin/esbuild)
if(NOT EXISTS ${MM_ESBUILD})
  message(FATAL_ERROR "esbuild not found at ${MM_ESBUILD}: run scripts/setup.sh (it installs tools/viewer's npm packages)")
endif()

file(GLOB MM_WEB_MODULES CONFIGURE_DEPENDS ${MM_WEB_DIR}/src/*.js)
set(MM_WEB_OUT ${CMAKE_CURRENT_BINARY_DIR}/web)
add_custom_command(
  OUTPUT ${MM_WEB_OUT}/viewer.js
  COMMAND ${CMAKE_COMMAND} -E env NODE_PATH=${PROJECT_SOURCE_DIR}/tools/viewer/node_modules
          ${MM_ESBUILD} ${MM_WEB_DIR}/src/main.js --bundle --minify --format=esm --target=es2020
          --log-level=warning --outfile=${MM_WEB_OUT}/viewer.js
  VERBATIM
  DEPENDS ${MM_WEB_MODULES}
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/tools/viewer
  COMMENT "Bundling the viewer page (esbuild)")

# PATH|CONTENT-TYPE|FILE, comma-separated (text types are served as UTF-8).
set(MM_WEB_ASSETS "/index.html|text/html|${MM_WEB_DIR}/index.html,/style.css|text/css|${MM_WEB_DIR}/style.css,\
/viewer.js|text/javascript|${MM_WEB_OUT}/viewer.js,/favicon.svg|image/svg+xml|${MM_WEB_DIR}/favicon.svg")
set(MM_WEB_ASSET_FILES ${MM_WEB_DIR}/index.html ${MM_WEB_DIR}/style.css ${MM_WEB_OUT}/viewer.js ${MM_WEB_DIR}/favicon.svg)
add_custom_command(
  OUTPUT ${MM_WEB_OUT}/web_assets.cpp
  COMMAND ${CMAKE_COMMAND} "-DASSETS=${MM_WEB_ASSETS}" -DOUTPUT=${MM_WEB_OUT}/web_assets.cpp
          -P ${CMAKE_CURRENT_LIST_DIR}/embed_assets.cmake
  VERBATIM
  DEPENDS ${MM_WEB_ASSET_FILES} ${CMAKE_CURRENT_LIST_DIR}/embed_assets.cmake
  COMMENT "Embedding the viewer page")

target_sources(multimorph_cli PRIVATE ${CMAKE_CURRENT_LIST_DIR}/http_server.cpp ${CMAKE_CURRENT_LIST_DIR}/view_api.cpp
                                     ${CMAKE_CURRENT_LIST_DIR}/api_requests.cpp
                                     ${MM_WEB_OUT}/web_assets.cpp)
target_include_directories(multimorph_cli PRIVATE ${CMAKE_CURRENT_LIST_DIR}/..)
target_link_libraries(multimorph_cli PRIVATE PkgConfig::CPP_HTTPLIB Threads::Threads)
