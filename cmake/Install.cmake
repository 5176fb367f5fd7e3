# Installs the library, its headers and an exported CMake package: find_package(multimorph).
include(CMakePackageConfigHelpers)

install(TARGETS multimorph multimorph_cli EXPORT multimorphTargets
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
# Public headers only: detail/ is internal (no public header includes one; a test checks it).
install(DIRECTORY src/multimorph DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h"
        PATTERN "detail" EXCLUDE)
install(EXPORT multimorphTargets NAMESPACE multimorph:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/multimorph)

configure_package_config_file(cmake/multimorphConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/multimorphConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/multimorph)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/multimorphConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/multimorphConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/multimorphConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/multimorph)
