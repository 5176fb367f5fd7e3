# The Blender add-on (blender/multimorph_blender): zipped into ${CMAKE_BINARY_DIR}/multimorph_blender.zip
# for Blender's Preferences > Add-ons > Install, and tested in Blender (blender/tests, ctest -R Blender).

file(GLOB MM_BLENDER_ADDON_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/multimorph_blender/*.py)
set(MM_BLENDER_ZIP ${CMAKE_BINARY_DIR}/multimorph_blender.zip)
# The files by name (no __pycache__), under the folder name Blender installs the add-on as.
set(zip_members "")
foreach(file ${MM_BLENDER_ADDON_FILES})
  file(RELATIVE_PATH member ${CMAKE_CURRENT_SOURCE_DIR} ${file})
  list(APPEND zip_members ${member})
endforeach()
add_custom_command(
  OUTPUT ${MM_BLENDER_ZIP}
  COMMAND ${CMAKE_COMMAND} -E rm -f ${MM_BLENDER_ZIP}
  COMMAND ${CMAKE_COMMAND} -E tar cf ${MM_BLENDER_ZIP} --format=zip -- ${zip_members}
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
  DEPENDS ${MM_BLENDER_ADDON_FILES}
  COMMENT "Zipping the Blender add-on into multimorph_blender.zip"
  VERBATIM)
add_custom_target(multimorph_blender_zip ALL DEPENDS ${MM_BLENDER_ZIP})

# Each case of tests/test_addon.py in its own Blender (--factory-startup; user scripts in a scratch
# folder, so installing the zip touches no real configuration). They need the Python module.
if(MM_BUILD_TESTS AND MM_BUILD_PYTHON)
  find_program(MM_BLENDER_EXECUTABLE blender)
  if(NOT MM_BLENDER_EXECUTABLE)
    # As the other real-client tests: a missing Blender fails (scripts/setup.sh installs it).
    set(MM_BLENDER_EXECUTABLE blender)
  endif()
  set(scratch ${CMAKE_BINARY_DIR}/blender-test)
  foreach(case Register MakeCompatible Landmarks Errors Blend ImportSet Install)
    add_test(NAME BlenderAddon${case}
             COMMAND ${MM_BLENDER_EXECUTABLE} --background --factory-startup --python-exit-code 1
                     --python ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_addon.py --
                     ${case} ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/python ${MM_BLENDER_ZIP}
                     $<TARGET_FILE:multimorph_cli> ${scratch}/${case})
    set_tests_properties(BlenderAddon${case} PROPERTIES
      TIMEOUT 120 LABELS blender_addon
      ENVIRONMENT "BLENDER_USER_SCRIPTS=${scratch}/${case}/scripts;BLENDER_USER_CONFIG=${scratch}/${case}/config;\
PYTHONDONTWRITEBYTECODE=1")
  endforeach()
endif()
