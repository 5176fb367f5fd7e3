# The `multimorph` Python module: pybind11 bindings of the shared library, with NumPy arrays.
# Built into ${CMAKE_CURRENT_BINARY_DIR}/multimorph (a complete package: PYTHONPATH=build/release/python)
# and installed to MM_PYTHON_INSTALL_DIR under the prefix.

# Debian's interpreter, which has NumPy: the `python3` first on PATH may be another one.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the module is built for")
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(Python 3.8 COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG)
if(NOT Python_FOUND OR NOT pybind11_FOUND)
  message(FATAL_ERROR "MM_BUILD_PYTHON needs Python headers and pybind11 (scripts/setup.sh installs python3-dev "
                      "and pybind11-dev); configure with -DMM_BUILD_PYTHON=OFF to build without the module")
endif()

set(MM_PYTHON_PACKAGE_DIR ${CMAKE_CURRENT_BINARY_DIR}/multimorph)
file(GLOB MM_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# NO_EXTRAS: no LTO or stripping of the module (the work is in the shared library; LTO only slows the build).
pybind11_add_module(_multimorph MODULE NO_EXTRAS ${MM_PYTHON_SOURCES})
target_link_libraries(_multimorph PRIVATE multimorph)
target_compile_options(_multimorph PRIVATE -Wall -Wextra)
target_compile_definitions(_multimorph PRIVATE MM_PYTHON_VERSION="${PROJECT_VERSION}")
set_target_properties(_multimorph PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${MM_PYTHON_PACKAGE_DIR})

# The pure-Python part, copied beside the extension (configure_file: an edit re-runs the copy).
foreach(file __init__.py __init__.pyi py.typed)
  configure_file(multimorph/${file} ${MM_PYTHON_PACKAGE_DIR}/${file} COPYONLY)
endforeach()

# Installed where the interpreter looks under the prefix: for Debian's, lib/python3/dist-packages
# under /usr and lib/pythonX.Y/dist-packages elsewhere (its /usr/local scheme); site-packages for
# others; "." under scikit-build-core (the wheel's root).
if(SKBUILD)
  set(default_dir .)
elseif(Python_SITEARCH MATCHES "dist-packages" AND CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  set(default_dir lib/python3/dist-packages)
elseif(Python_SITEARCH MATCHES "dist-packages")
  set(default_dir lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages)
else()
  set(default_dir lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/site-packages)
endif()
set(MM_PYTHON_INSTALL_DIR ${default_dir} CACHE STRING "Where `multimorph/` is installed, relative to the prefix")
file(RELATIVE_PATH to_lib /prefix/${MM_PYTHON_INSTALL_DIR}/multimorph /prefix/${CMAKE_INSTALL_LIBDIR})
set_target_properties(_multimorph PROPERTIES INSTALL_RPATH "$ORIGIN/${to_lib}")
install(TARGETS _multimorph LIBRARY DESTINATION ${MM_PYTHON_INSTALL_DIR}/multimorph)
install(FILES multimorph/__init__.py multimorph/__init__.pyi multimorph/py.typed
        DESTINATION ${MM_PYTHON_INSTALL_DIR}/multimorph)

# pytest, one ctest per test file (Python<Topic>), against the build-tree package and the CLI it is compared with.
if(MM_BUILD_TESTS)
  execute_process(COMMAND ${Python_EXECUTABLE} -c "import numpy, pytest" RESULT_VARIABLE no_pytest OUTPUT_QUIET
                  ERROR_QUIET)
  if(no_pytest)
    message(WARNING "${Python_EXECUTABLE} lacks numpy or pytest (python3-numpy, python3-pytest): no Python tests")
  else()
    file(GLOB MM_PYTHON_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
    foreach(test ${MM_PYTHON_TESTS})
      get_filename_component(topic ${test} NAME_WE)
      string(REGEX REPLACE "^test_" "" topic ${topic})
      string(SUBSTRING ${topic} 0 1 first)
      string(TOUPPER ${first} first)
      string(SUBSTRING ${topic} 1 -1 rest)
      add_test(NAME Python${first}${rest}
               COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${test}
               WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
      set_tests_properties(Python${first}${rest} PROPERTIES
        ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};MM_CLI=$<TARGET_FILE:multimorph_cli>;PYTHONDONTWRITEBYTECODE=1;\
MM_BUILD_DIR=${CMAKE_BINARY_DIR};MM_PYTHON_INSTALL_DIR=${MM_PYTHON_INSTALL_DIR};CMAKE_COMMAND=${CMAKE_COMMAND}")
    endforeach()
  endif()
endif()
