# The Python module `hfdem` (docs/python.md): python/hfdem/*.py and the
# compiled _hfdem (pybind11, Debian's pybind11-dev) into
# <build>/python/hfdem, so that PYTHONPATH=<build>/python python3 finds it.
# Built for Debian's /usr/bin/python3 (the one with Debian's NumPy, YAML and
# VTK), even when another python3 comes first on PATH.
set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "the Python the module is built for and tested with")
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG REQUIRED)

set(HFDEM_PYTHON_DIR ${PROJECT_BINARY_DIR}/python/hfdem)
pybind11_add_module(_hfdem MODULE hfdem_module.cpp)
target_link_libraries(_hfdem PRIVATE hfdem_api)
set_target_properties(_hfdem PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${HFDEM_PYTHON_DIR})

file(GLOB HFDEM_PY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/hfdem/*.py)
set(_copied)
foreach(f ${HFDEM_PY_SOURCES})
  get_filename_component(n ${f} NAME)
  add_custom_command(OUTPUT ${HFDEM_PYTHON_DIR}/${n} COMMAND ${CMAKE_COMMAND} -E copy_if_different ${f}
                     ${HFDEM_PYTHON_DIR}/${n} DEPENDS ${f})
  list(APPEND _copied ${HFDEM_PYTHON_DIR}/${n})
endforeach()
add_custom_target(hfdem_python ALL DEPENDS ${_copied} _hfdem)

# `cmake --install`: where Debian's python3 looks for packages of the
# install prefix (/usr/local/lib/python3.X/dist-packages by default).
set(HFDEM_PYTHON_INSTALL_DIR
    "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages/hfdem"
    CACHE STRING "where cmake --install puts the module (relative to CMAKE_INSTALL_PREFIX)")
install(TARGETS _hfdem LIBRARY DESTINATION ${HFDEM_PYTHON_INSTALL_DIR})
install(FILES ${HFDEM_PY_SOURCES} DESTINATION ${HFDEM_PYTHON_INSTALL_DIR})
