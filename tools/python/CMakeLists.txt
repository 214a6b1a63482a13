# The Python binding (issue 19 item 2, tools/python/cavplatoon): pure Python over ctypes, so
# nothing is compiled. Each tree gets a copy of the package with _libpath.py naming the
# libcavplatoon.so of that tree:
#   build:   build/python/cavplatoon (PYTHONPATH=build/python), the build's library;
#   install: <prefix>/${CP_PYTHON_DIR}/cavplatoon, the installed library (its SONAME link).
# The source tree's own package (PYTHONPATH=tools/python) has no _libpath.py and finds
# build/libcavplatoon.so or $CAVPLATOON_LIB (see its module comment).
set(CP_PYTHON_DIR "lib/python3/dist-packages" CACHE STRING
    "where cmake --install puts the Python package cavplatoon (relative to the prefix)")
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/cavplatoon/__init__.py
               ${CMAKE_BINARY_DIR}/python/cavplatoon/__init__.py COPYONLY)
file(GENERATE OUTPUT ${CMAKE_BINARY_DIR}/python/cavplatoon/_libpath.py
     CONTENT "LIBRARY = \"$<TARGET_FILE:cavplatoon_lib>\"\n")
install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/cavplatoon/__init__.py
        DESTINATION ${CP_PYTHON_DIR}/cavplatoon)
# The installed library's path is known only at install time (cmake --install --prefix P).
install(CODE "
  set(_py \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${CP_PYTHON_DIR}/cavplatoon\")
  set(_lib \"\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR}/$<TARGET_SONAME_FILE_NAME:cavplatoon_lib>\")
  message(STATUS \"Installing: \${_py}/_libpath.py (\${_lib})\")
  file(WRITE \"\${_py}/_libpath.py\" \"LIBRARY = \\\"\${_lib}\\\"\\n\")")
