# The Python module's tests (pytest, Debian's python3-pytest), run by CTest
# with the interpreter the module is built for (Python3_EXECUTABLE, pinned to
# /usr/bin/python3 in python/CMakeLists.txt). One CTest test per file.
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest" RESULT_VARIABLE _no_pytest OUTPUT_QUIET ERROR_QUIET)
if(_no_pytest)
  message(WARNING "pytest is missing for ${Python3_EXECUTABLE}: the Python tests are not registered "
                  "(bash scripts/install-deps.sh installs python3-pytest)")
  return()
endif()
file(GLOB _py_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(t ${_py_tests})
  get_filename_component(n ${t} NAME_WE)
  add_test(NAME python.${n}
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${t}
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(python.${n} PROPERTIES LABELS python
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;HFDEM_BIN=$<TARGET_FILE:hfdem>;HFDEM_SOURCE_DIR=${PROJECT_SOURCE_DIR};OMP_NUM_THREADS=1")
endforeach()

# One example runs in the default suite (the others by hand, README).
add_test(NAME python.example_cyclic_loading
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/cyclic_loading.py --quick
                 --out ${CMAKE_CURRENT_BINARY_DIR}/example_cyclic)
set_tests_properties(python.example_cyclic_loading PROPERTIES LABELS python
  ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;OMP_NUM_THREADS=1;MPLBACKEND=Agg")

# `cmake --install` into a private prefix: the installed package imports and
# builds a case without the build tree on PYTHONPATH (Debian's python3 looks
# in <prefix>/lib/python3.X/dist-packages for prefix /usr/local).
add_test(NAME python.install
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DPREFIX=${CMAKE_CURRENT_BINARY_DIR}/install
                 -DPYTHON=${Python3_EXECUTABLE} -DINSTALL_DIR=${HFDEM_PYTHON_INSTALL_DIR}
                 -DCASE=${PROJECT_SOURCE_DIR}/tests/cli/valid_small.yaml -P ${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake)
set_tests_properties(python.install PROPERTIES LABELS python)
