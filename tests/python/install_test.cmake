# python.install: cmake --install BUILD_DIR --prefix PREFIX, then import the
# installed hfdem (and nothing from the build tree) and load a case.
file(REMOVE_RECURSE ${PREFIX})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${PREFIX} RESULT_VARIABLE rc OUTPUT_QUIET)
if(rc)
  message(FATAL_ERROR "cmake --install failed: ${rc}")
endif()
set(site ${PREFIX}/${INSTALL_DIR}/..)
execute_process(
  COMMAND ${CMAKE_COMMAND} -E env --unset=PYTHONPATH ${PYTHON} -c
    "import site, sys; site.addsitedir('${site}'); import hfdem, os; f = os.path.realpath(hfdem.__file__); assert f.startswith(os.path.realpath('${PREFIX}')), f; s = hfdem.load_case('${CASE}'); s.run(); assert s.step_count == 50; print('installed hfdem', hfdem.__version__, 'at', f)"
  WORKING_DIRECTORY ${PREFIX} RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "the installed module does not import: ${rc}")
endif()
if(NOT EXISTS ${PREFIX}/bin/hfdem)
  message(FATAL_ERROR "cmake --install did not install bin/hfdem")
endif()
