# The Python module (python/isosurf): the package's .py files and the
# _isosurf extension over the static library, assembled in
# ${CMAKE_BINARY_DIR}/python so that tests import it with PYTHONPATH.
# Debian's python3 (scripts/setup-deps installs it with numpy and pytest);
# skipped with a message when there is no python3 with numpy headers.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module NumPy)
if(NOT Python3_NumPy_FOUND OR NOT Python3_Development.Module_FOUND)
  message(STATUS "isosurf: Python module not built (needs python3-dev and python3-numpy)")
  return()
endif()

set(ISOSURF_PYTHON_DIR ${CMAKE_BINARY_DIR}/python)
# The extension's wrappers, split by subject (see _isosurf.c's header);
# setup.py compiles the same files.
Python3_add_library(isosurf_python MODULE WITH_SOABI isosurf/_isosurf.c isosurf/_cell_values.c
                    isosurf/_unstructured.c isosurf/_common.c isosurf/_mesh.c
                    isosurf/_preprocess.c)
set_target_properties(isosurf_python PROPERTIES
  OUTPUT_NAME _isosurf
  LIBRARY_OUTPUT_DIRECTORY ${ISOSURF_PYTHON_DIR}/isosurf)
target_link_libraries(isosurf_python PRIVATE isosurf Python3::NumPy)
# index_check.h: the library's triangle-index range check (isosurf__check_indices).
target_include_directories(isosurf_python PRIVATE ${PROJECT_SOURCE_DIR}/src/core)

file(GLOB ISOSURF_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/isosurf/*.py)
foreach(py ${ISOSURF_PYTHON_SOURCES})
  get_filename_component(name ${py} NAME)
  configure_file(${py} ${ISOSURF_PYTHON_DIR}/isosurf/${name} COPYONLY)
endforeach()

if(ISOSURF_BUILD_TESTS)
  add_test(NAME python
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python PROPERTIES
    ENVIRONMENT "PYTHONPATH=${ISOSURF_PYTHON_DIR};ISOSURF_BUILD_DIR=${CMAKE_BINARY_DIR}")
  # setup.py builds the extension with the library sources, offline.
  add_test(NAME python_pip_install
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/pip_install.sh ${Python3_EXECUTABLE}
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/pip_install)
endif()
