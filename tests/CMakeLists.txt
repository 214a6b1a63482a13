# Unit tests: every tests/test_<module>.c is one cmocka executable linked against cp_core
# only (no SUMO), labelled "unit". SUMO integration tests are scripts or programs that run
# the real CLI; they are labelled "sumo" and registered below by name.
pkg_check_modules(CMOCKA REQUIRED IMPORTED_TARGET cmocka)

file(GLOB CP_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.c)
foreach(src ${CP_UNIT_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  if(name STREQUAL "test_api")
    # the public API through the shared library alone, as a client sees it
    target_link_libraries(${name} PRIVATE cavplatoon::cavplatoon PkgConfig::CMOCKA m)
  else()
    target_link_libraries(${name} PRIVATE cp_core PkgConfig::CMOCKA)
  endif()
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES LABELS unit TIMEOUT 300
                       ENVIRONMENT "CP_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
endforeach()

# Integration tests: shell scripts tests/itest_<name>.sh, run with the built CLI.
file(GLOB CP_SUMO_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/itest_*.sh)
foreach(script ${CP_SUMO_TESTS})
  get_filename_component(name ${script} NAME_WE)
  add_test(NAME ${name} COMMAND bash ${script})
  set_tests_properties(${name} PROPERTIES LABELS sumo TIMEOUT 900
    ENVIRONMENT "CP_SOURCE_DIR=${CMAKE_SOURCE_DIR};CP_BUILD_DIR=${CMAKE_BINARY_DIR};CAVPLATOON=$<TARGET_FILE:cavplatoon>;SUMO_HOME=/usr/share/sumo;PYTHON=/usr/bin/python3")
endforeach()

# Tool tests: Python scripts tests/ttest_<name>.py run with Debian's /usr/bin/python3,
# labelled "tools" (they may call the built CLI too).
file(GLOB CP_TOOL_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ttest_*.py)
foreach(script ${CP_TOOL_TESTS})
  get_filename_component(name ${script} NAME_WE)
  add_test(NAME ${name} COMMAND /usr/bin/python3 ${script})
  set_tests_properties(${name} PROPERTIES LABELS tools TIMEOUT 900
    ENVIRONMENT "CP_SOURCE_DIR=${CMAKE_SOURCE_DIR};CP_BUILD_DIR=${CMAKE_BINARY_DIR};CAVPLATOON=$<TARGET_FILE:cavplatoon>;SUMO_HOME=/usr/share/sumo;PYTHON=/usr/bin/python3")
endforeach()

# The C layout of cavplatoon.h's structures, flags and enums (tests/api_layout.c) that
# ttest_python_binding compares with the Python binding's ctypes declarations.
add_executable(api_layout api_layout.c)
target_link_libraries(api_layout PRIVATE cavplatoon::cavplatoon)
