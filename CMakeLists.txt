# cavplatoon: a C controller for connected automated vehicles, coupled to SUMO.
#
# Targets: cp_core (pure C11 models and the controller, no SUMO), libcavplatoon.so (the same
# objects: the public C API, src/cavplatoon.h), sv_shim (the C++17 bridge over libsumo or
# libtraci, the only code that includes SUMO), the step loop (src/sim.c, a client of the API)
# and the cavplatoon CLI.
cmake_minimum_required(VERSION 3.18)
project(cavplatoon VERSION 0.2.0 LANGUAGES C CXX)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

option(CP_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CP_WERROR "Treat warnings as errors" ON)

add_compile_options(-Wall -Wextra -Wshadow -Wno-unused-parameter)
if(CP_WERROR)
  add_compile_options(-Werror)
endif()
if(CP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(SUMO REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(INIH REQUIRED IMPORTED_TARGET inih)
pkg_check_modules(JANSSON REQUIRED IMPORTED_TARGET jansson)
pkg_check_modules(GSL REQUIRED IMPORTED_TARGET gsl)
find_package(ZLIB REQUIRED) # the .gz NGSIM speed field (src/field.c)

# Pure C models and the controller of the public API (cavplatoon.h, src/ctl.c): every
# src/*.c except the SUMO loop (sim.c, sim_gui.c: the only users of the shim) and the CLI.
file(GLOB CP_CORE_SRC CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/*.c)
list(FILTER CP_CORE_SRC EXCLUDE REGEX "/(main|sim|sim_gui|cli_[a-z_]+)\\.c$")
add_library(cp_core STATIC ${CP_CORE_SRC})
target_include_directories(cp_core PUBLIC ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(cp_core PUBLIC PkgConfig::INIH PkgConfig::JANSSON PkgConfig::GSL ZLIB::ZLIB
                                     m)
target_compile_definitions(cp_core PUBLIC _POSIX_C_SOURCE=200809L)
# Default paths of the configuration (scenario files, NGSIM data) are relative to the
# project's root, wherever the command runs from.
target_compile_definitions(cp_core PRIVATE CP_PROJECT_ROOT="${CMAKE_SOURCE_DIR}")
# Position-independent: the same objects also make libcavplatoon.so (below).
set_target_properties(cp_core PROPERTIES POSITION_INDEPENDENT_CODE ON)

include(GNUInstallDirs) # before the install interface below uses CMAKE_INSTALL_INCLUDEDIR
# libcavplatoon.so: the controller's public C API (src/cavplatoon.h, issue 19) for a user's
# own SUMO loop. The objects of cp_core, whole, exporting only the API's functions (a
# version script: everything else stays internal); no libsumo (the client brings its own
# SUMO). SONAME libcavplatoon.so.<API version>.
file(STRINGS ${CMAKE_SOURCE_DIR}/src/cavplatoon.h CP_API_LINE
     REGEX "^#define CAVPLATOON_API_VERSION [0-9]+")
string(REGEX REPLACE ".* ([0-9]+)$" "\\1" CP_API_VERSION "${CP_API_LINE}")
# the build tree's include folder holds the public header alone, like the install tree
configure_file(${CMAKE_SOURCE_DIR}/src/cavplatoon.h ${CMAKE_BINARY_DIR}/include/cavplatoon.h
               COPYONLY)
set(CP_API_MAP ${CMAKE_BINARY_DIR}/cavplatoon.map)
file(WRITE ${CP_API_MAP} "CAVPLATOON_${CP_API_VERSION} {\n  global:\n    cp_controller_*;\n"
     "    cp_status_name;\n    cp_api_version;\n    cp_mode_name;\n    cp_svis_param_name;\n"
     "  local:\n    *;\n};\n")
add_library(cavplatoon_lib SHARED ${CMAKE_SOURCE_DIR}/src/cavplatoon.h)
set_target_properties(cavplatoon_lib PROPERTIES OUTPUT_NAME cavplatoon EXPORT_NAME cavplatoon
  VERSION ${CP_API_VERSION}.${PROJECT_VERSION_MINOR}.${PROJECT_VERSION_PATCH}
  SOVERSION ${CP_API_VERSION} LINKER_LANGUAGE C PUBLIC_HEADER ${CMAKE_SOURCE_DIR}/src/cavplatoon.h
  LINK_DEPENDS ${CP_API_MAP})
target_link_libraries(cavplatoon_lib PRIVATE "$<LINK_LIBRARY:WHOLE_ARCHIVE,cp_core>")
target_link_options(cavplatoon_lib PRIVATE -Wl,--version-script=${CP_API_MAP}
                                           -Wl,--no-undefined)
target_include_directories(cavplatoon_lib INTERFACE
  $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
add_library(cavplatoon::cavplatoon ALIAS cavplatoon_lib)

# cmake --install build --prefix P: P/lib/libcavplatoon.so*, P/include/cavplatoon.h,
# P/lib/pkgconfig/cavplatoon.pc, P/lib/cmake/cavplatoon/ (find_package(cavplatoon) gives
# cavplatoon::cavplatoon).
include(CMakePackageConfigHelpers)
install(TARGETS cavplatoon_lib EXPORT cavplatoonTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        PUBLIC_HEADER DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT cavplatoonTargets NAMESPACE cavplatoon::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cavplatoon)
file(WRITE ${CMAKE_BINARY_DIR}/cavplatoonConfig.cmake
     "# find_package(cavplatoon): the imported target cavplatoon::cavplatoon\n"
     "include(\"\${CMAKE_CURRENT_LIST_DIR}/cavplatoonTargets.cmake\")\n")
write_basic_package_version_file(${CMAKE_BINARY_DIR}/cavplatoonConfigVersion.cmake
  VERSION ${CP_API_VERSION}.${PROJECT_VERSION_MINOR}.${PROJECT_VERSION_PATCH}
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_BINARY_DIR}/cavplatoonConfig.cmake
              ${CMAKE_BINARY_DIR}/cavplatoonConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cavplatoon)
# ${prefix} relative to the .pc file, so that a copied install tree still works
file(CONFIGURE OUTPUT ${CMAKE_BINARY_DIR}/cavplatoon.pc @ONLY CONTENT
"prefix=\${pcfiledir}/../..
libdir=\${prefix}/@CMAKE_INSTALL_LIBDIR@
includedir=\${prefix}/@CMAKE_INSTALL_INCLUDEDIR@

Name: cavplatoon
Description: cavplatoon's controller for connected automated vehicles (C API, no SUMO)
Version: @CP_API_VERSION@.@PROJECT_VERSION_MINOR@.@PROJECT_VERSION_PATCH@
Cflags: -I\${includedir}
Libs: -L\${libdir} -lcavplatoon
")
install(FILES ${CMAKE_BINARY_DIR}/cavplatoon.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# The shim, built once against libsumo (in-process) and once against libtraci (socket,
# drives a running sumo-gui). src/ does not change between the two.
foreach(flavour sumo traci)
  add_library(sv_shim_${flavour} STATIC ${CMAKE_SOURCE_DIR}/shim/sumo_shim.cpp)
  target_include_directories(sv_shim_${flavour} PUBLIC ${CMAKE_SOURCE_DIR}/shim
                                                        ${CMAKE_SOURCE_DIR}/src)
  target_link_libraries(sv_shim_${flavour} PUBLIC SUMO::lib${flavour}cpp)
endforeach()
target_compile_definitions(sv_shim_traci PRIVATE SV_USE_LIBTRACI=1)

file(GLOB CP_SIM_SRC CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/sim.c
     ${CMAKE_SOURCE_DIR}/src/sim_gui.c ${CMAKE_SOURCE_DIR}/src/cli_*.c
     ${CMAKE_SOURCE_DIR}/src/main.c)
# cavplatoon is a small launcher (libc only) that execs cavplatoon-libsumo, the CLI: it
# blocks SIGINT/SIGTERM for `run` while the loader maps libsumo (src/launcher/launch.c).
add_executable(cavplatoon-libsumo ${CP_SIM_SRC})
target_link_libraries(cavplatoon-libsumo PRIVATE cp_core sv_shim_sumo)
set_target_properties(cavplatoon-libsumo PROPERTIES LINKER_LANGUAGE CXX)
# tools/bench's floor rows: libsumo's own cost through the shim (tools/floor/cp_floor.c)
add_executable(cp_floor ${CMAKE_SOURCE_DIR}/tools/floor/cp_floor.c)
target_link_libraries(cp_floor PRIVATE cp_core sv_shim_sumo)
set_target_properties(cp_floor PROPERTIES LINKER_LANGUAGE CXX)
add_executable(cavplatoon ${CMAKE_SOURCE_DIR}/src/launcher/launch.c)
add_dependencies(cavplatoon cavplatoon-libsumo cavplatoon-traci)
add_executable(cavplatoon-traci ${CP_SIM_SRC})
target_link_libraries(cavplatoon-traci PRIVATE cp_core sv_shim_traci)
set_target_properties(cavplatoon-traci PROPERTIES LINKER_LANGUAGE CXX)
target_compile_definitions(cavplatoon-traci PRIVATE CP_TRACI_BUILD=1)
# `cavplatoon --version` prints the project version (src/main.c)
foreach(cli cavplatoon-libsumo cavplatoon-traci)
  target_compile_definitions(${cli} PRIVATE CP_VERSION="${PROJECT_VERSION}")
endforeach()

# The Python binding over libcavplatoon (tools/python/CMakeLists.txt)
add_subdirectory(tools/python)

enable_testing()
add_subdirectory(tests)

# ---------------------------------------------------------------------------------------
# Fuzzing (issue 11 item 3): libFuzzer targets tests/fuzz/fuzz_<reader>.c linked with
# cp_core only, and one ctest entry per target (label "fuzz") that runs the regression
# inputs in tests/fuzz/regress/<reader>/ and then fuzzes from tests/fuzz/seed/<reader>/ for
# CP_FUZZ_SECONDS (default 30). clang only, in its own build folder:
#   CC=clang-14 cmake -S . -B build-fuzz -DCMAKE_C_COMPILER=clang-14 -DCP_FUZZ=ON
#   cmake --build build-fuzz --target cp_fuzz
option(CP_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
if(CP_FUZZ)
  if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "CP_FUZZ needs clang (-DCMAKE_C_COMPILER=clang-14)")
  endif()
  set(CP_FUZZ_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=undefined
                    -fno-omit-frame-pointer)
  # cp_core gets coverage instrumentation only; the fuzzer's main() comes with the targets.
  target_compile_options(cp_core PRIVATE ${CP_FUZZ_FLAGS} -fsanitize=fuzzer-no-link)
  add_custom_target(cp_fuzz)
  foreach(reader config ngsim profile field openacc)
    add_executable(fuzz_${reader} ${CMAKE_SOURCE_DIR}/tests/fuzz/fuzz_${reader}.c)
    target_compile_options(fuzz_${reader} PRIVATE ${CP_FUZZ_FLAGS} -fsanitize=fuzzer)
    target_link_options(fuzz_${reader} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_libraries(fuzz_${reader} PRIVATE cp_core)
    add_dependencies(cp_fuzz fuzz_${reader})
    add_test(NAME fuzz_${reader}
             COMMAND bash ${CMAKE_SOURCE_DIR}/tests/fuzz/run-fuzz.sh
                     $<TARGET_FILE:fuzz_${reader}> ${reader})
    set_tests_properties(fuzz_${reader} PROPERTIES LABELS fuzz TIMEOUT 600
      ENVIRONMENT "CP_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
  endforeach()
endif()
