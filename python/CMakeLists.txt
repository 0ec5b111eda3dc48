# The Python module `kytoon` (docs/python.md): the compiled core _kytoon and the package's
# pure-Python layer, laid out as a package in the build tree (PYTHONPATH=build/python) and
# installed under KYTOON_PYTHON_INSTALL_DIR.
pybind11_add_module(_kytoon kytoon_module.cc)
target_link_libraries(_kytoon PRIVATE kytoon::app kytoon_warnings)
set_target_properties(_kytoon PROPERTIES LIBRARY_OUTPUT_DIRECTORY
                      "${CMAKE_CURRENT_BINARY_DIR}/kytoon")
configure_file(kytoon/__init__.py "${CMAKE_CURRENT_BINARY_DIR}/kytoon/__init__.py" COPYONLY)

install(TARGETS _kytoon LIBRARY DESTINATION "${KYTOON_PYTHON_INSTALL_DIR}/kytoon")
install(FILES kytoon/__init__.py DESTINATION "${KYTOON_PYTHON_INSTALL_DIR}/kytoon")

if(BUILD_TESTING)
  add_test(NAME python.pytest
           COMMAND "${Python3_EXECUTABLE}" -m pytest -q -p no:cacheprovider
                   "${CMAKE_CURRENT_SOURCE_DIR}/tests"
           WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}")
  set_tests_properties(python.pytest PROPERTIES
                       ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};KYTOON_CLI=$<TARGET_FILE:kytoon>;PYTHONDONTWRITEBYTECODE=1"
                       TIMEOUT 300)
endif()
