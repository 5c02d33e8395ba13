# Install (issue 29): `cmake --install BUILD [--prefix P]`, or `make install
# PREFIX=P`, puts in the prefix
#   include/isosurf.h
#   lib/libisosurf.a, lib/libisosurf.so.0.1.0 (SONAME libisosurf.so.0)
#   lib/isosurf/libisosurf_dicom.so   the DICOM module, private to isosurf
#   lib/pkgconfig/isosurf.pc
#   lib/cmake/isosurf/                find_package(isosurf): isosurf::isosurf
#                                     (static) and isosurf::isosurf_shared
#   bin/isosurf
#   share/man/man1/isosurf.1, share/bash-completion/completions/isosurf
#                                     made from the CLI's help (cli_docs.cmake)
#   with MPI: include/isosurf_mpi.h, lib/libisosurf_mpi.a, bin/isosurf-mpi,
#   lib/pkgconfig/isosurf_mpi.pc (the MPI block below)
# (lib being GNUInstallDirs' CMAKE_INSTALL_LIBDIR). Included at the end of
# the top CMakeLists.txt, once the targets are complete.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# Off by default where isosurf is another project's add_subdirectory (bench/,
# a user's tree), whose `cmake --install` should not carry isosurf along.
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  option(ISOSURF_INSTALL "Install rules for the library, the CLI and the packages" ON)
else()
  option(ISOSURF_INSTALL "Install rules for the library, the CLI and the packages" OFF)
endif()

set(ISOSURF_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/isosurf)
set(ISOSURF_INSTALL_PRIVATE_LIBDIR ${CMAKE_INSTALL_LIBDIR}/isosurf)

# The shared library: the static library's objects (built PIC), linked with
# its dependencies. Only the header's functions are exported, by a version
# script listed from include/isosurf.h (every declaration starts a line);
# the internal globals (isosurf__*) stay local. tests/install/exports.sh
# checks the two lists agree.
file(STRINGS ${PROJECT_SOURCE_DIR}/include/isosurf.h _isosurf_decls
     REGEX "^[A-Za-z_].*[ *]isosurf_[a-z0-9_]+\\(")
set(_isosurf_exports "")
foreach(_line IN LISTS _isosurf_decls)
  string(REGEX MATCH "[ *](isosurf_[a-z0-9_]+)\\(" _match "${_line}")
  string(APPEND _isosurf_exports "    ${CMAKE_MATCH_1};\n")
endforeach()
set(ISOSURF_VERSION_SCRIPT ${CMAKE_CURRENT_BINARY_DIR}/isosurf.map)
file(CONFIGURE OUTPUT ${ISOSURF_VERSION_SCRIPT} CONTENT
     "/* made by cmake/install.cmake from include/isosurf.h */
{
  global:
${_isosurf_exports}  local:
    *;
};
")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             ${PROJECT_SOURCE_DIR}/include/isosurf.h)

add_library(isosurf_shared SHARED $<TARGET_OBJECTS:isosurf>)
get_target_property(_isosurf_link_libraries isosurf LINK_LIBRARIES)
target_link_libraries(isosurf_shared PRIVATE ${_isosurf_link_libraries})
target_link_options(isosurf_shared PRIVATE "LINKER:--version-script=${ISOSURF_VERSION_SCRIPT}"
                                           "LINKER:--no-undefined")
set_target_properties(isosurf_shared PROPERTIES
  OUTPUT_NAME isosurf VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
  EXPORT_NAME isosurf_shared LINK_DEPENDS ${ISOSURF_VERSION_SCRIPT})
target_include_directories(isosurf_shared INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)

# The static target's include folder, in the build tree and once installed.
set_target_properties(isosurf PROPERTIES
  INTERFACE_INCLUDE_DIRECTORIES $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  EXPORT_NAME isosurf)

if(ISOSURF_INSTALL)
  install(FILES include/isosurf.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(FILES LICENSE DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/isosurf)
  install(TARGETS isosurf isosurf_shared EXPORT isosurfTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
          INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  if(ISOSURF_BUILD_CLI)
    install(TARGETS isosurf_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
  if(ISOSURF_DICOM_FOUND)
    # Found from the installed program by the path below, relative to its
    # folder (relocatable), then at the configured prefix (a program of the
    # user's linking libisosurf): src/io/volume/dicom_module.c.
    install(TARGETS isosurf_dicom LIBRARY DESTINATION ${ISOSURF_INSTALL_PRIVATE_LIBDIR})
    file(RELATIVE_PATH _isosurf_dicom_relative /p/${CMAKE_INSTALL_BINDIR}
         /p/${ISOSURF_INSTALL_PRIVATE_LIBDIR}/libisosurf_dicom.so)
    target_compile_definitions(isosurf PRIVATE
      ISOSURF_DICOM_MODULE_RELATIVE="${_isosurf_dicom_relative}"
      ISOSURF_DICOM_MODULE_INSTALLED="${CMAKE_INSTALL_FULL_LIBDIR}/isosurf/libisosurf_dicom.so")
  endif()

  # pkg-config: prefix found from the .pc file's own folder, so that
  # `cmake --install --prefix` anywhere gives a working file.
  file(RELATIVE_PATH ISOSURF_PC_TO_PREFIX /p/${CMAKE_INSTALL_LIBDIR}/pkgconfig /p)
  string(REGEX REPLACE "/$" "" ISOSURF_PC_TO_PREFIX "${ISOSURF_PC_TO_PREFIX}")
  set(ISOSURF_PC_LIBS_PRIVATE "-lz -lpng -lm -lpthread -ldl")
  if(OpenMP_C_FOUND)
    set(ISOSURF_PC_LIBS_PRIVATE "${OpenMP_C_FLAGS} ${ISOSURF_PC_LIBS_PRIVATE}")
  endif()
  if(TIFF_FOUND AND NOT ISOSURF_TIFF_SONAME)
    string(APPEND ISOSURF_PC_LIBS_PRIVATE " -ltiff")
  endif()
  configure_file(cmake/install/isosurf.pc.in ${CMAKE_CURRENT_BINARY_DIR}/isosurf.pc @ONLY)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/isosurf.pc
          DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

  # The CMake package.
  set(ISOSURF_CONFIG_NEEDS_OPENMP ${OpenMP_C_FOUND})
  set(ISOSURF_CONFIG_NEEDS_TIFF OFF)
  if(TIFF_FOUND AND NOT ISOSURF_TIFF_SONAME)
    set(ISOSURF_CONFIG_NEEDS_TIFF ON)
  endif()
  install(EXPORT isosurfTargets NAMESPACE isosurf:: DESTINATION ${ISOSURF_INSTALL_CMAKEDIR})
  configure_package_config_file(cmake/install/isosurfConfig.cmake.in
    ${CMAKE_CURRENT_BINARY_DIR}/isosurfConfig.cmake INSTALL_DESTINATION ${ISOSURF_INSTALL_CMAKEDIR})
  write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/isosurfConfigVersion.cmake
    VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/isosurfConfig.cmake
                ${CMAKE_CURRENT_BINARY_DIR}/isosurfConfigVersion.cmake
          DESTINATION ${ISOSURF_INSTALL_CMAKEDIR})
endif()

# MPI (issue 25), where tools/isosurf-mpi found MPI: include/isosurf_mpi.h,
# lib/libisosurf_mpi.a, bin/isosurf-mpi and lib/pkgconfig/isosurf_mpi.pc
# (Requires: isosurf; MPI itself comes from the caller's mpicc).
if(ISOSURF_INSTALL AND TARGET isosurf_mpi)
  install(FILES include/isosurf_mpi.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(TARGETS isosurf_mpi ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(TARGETS isosurf_mpi_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/isosurf_mpi.pc @ONLY CONTENT
       "prefix=\${pcfiledir}/@ISOSURF_PC_TO_PREFIX@
includedir=\${prefix}/@CMAKE_INSTALL_INCLUDEDIR@
libdir=\${prefix}/@CMAKE_INSTALL_LIBDIR@

Name: isosurf_mpi
Description: Distributed isosurface extraction on MPI (compile and link with mpicc)
Version: @PROJECT_VERSION@
Requires: isosurf
Cflags: -I\${includedir}
Libs: -L\${libdir} -lisosurf_mpi
Libs.private: -lpthread
")
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/isosurf_mpi.pc
          DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
endif()

if(ISOSURF_BUILD_TESTS)
  # The version in one place.
  set(_isosurf_python "")
  set(_isosurf_pythonpath "")
  if(TARGET isosurf_python)
    get_directory_property(_isosurf_python DIRECTORY python DEFINITION Python3_EXECUTABLE)
    set(_isosurf_pythonpath ${CMAKE_BINARY_DIR}/python)
  endif()
  if(ISOSURF_BUILD_CLI)
    add_test(NAME version COMMAND bash ${PROJECT_SOURCE_DIR}/tests/install/version.sh
             ${PROJECT_SOURCE_DIR} ${PROJECT_VERSION} $<TARGET_FILE:isosurf_cli>
             "${_isosurf_python}" "${_isosurf_pythonpath}")
  endif()
  # Every symbol libisosurf.so exports is declared in the header, and back.
  add_test(NAME shared_exports COMMAND bash ${PROJECT_SOURCE_DIR}/tests/install/exports.sh
           $<TARGET_FILE:isosurf_shared> ${PROJECT_SOURCE_DIR}/include/isosurf.h)
  # The header as C++ (g++ -Wall -Wextra -Werror).
  add_test(NAME header_cxx COMMAND bash ${PROJECT_SOURCE_DIR}/tests/install/header_cxx.sh
           ${PROJECT_SOURCE_DIR})
  # The C and Python snippets of the README and the docs are the examples' code.
  add_test(NAME doc_snippets COMMAND bash ${PROJECT_SOURCE_DIR}/tests/install/doc_snippets.sh
           ${PROJECT_SOURCE_DIR})
  # `pip wheel ./python`, installed into a fresh venv, passes the Python tests
  # there (once: the sanitizer build would make the same wheel again).
  if(_isosurf_python AND ISOSURF_BUILD_CLI AND NOT ISOSURF_SANITIZE)
    add_test(NAME python_wheel COMMAND bash ${PROJECT_SOURCE_DIR}/tests/install/python_wheel.sh
             ${_isosurf_python} ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/tests/tmp_python_wheel
             $<TARGET_FILE:isosurf_cli>)
    set_tests_properties(python_wheel PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
  endif()
  # docs/recipes.md runs as written (its sh and python blocks).
  if(_isosurf_python AND ISOSURF_BUILD_CLI)
    add_test(NAME recipes COMMAND bash ${PROJECT_SOURCE_DIR}/tests/install/recipes.sh
             ${PROJECT_SOURCE_DIR} $<TARGET_FILE:isosurf_cli> ${_isosurf_python}
             ${_isosurf_pythonpath} ${CMAKE_BINARY_DIR}/tests/tmp_recipes)
    set_tests_properties(recipes PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
  endif()
  # Install into a temporary prefix and use it from another folder (not in
  # sanitizer builds, whose library needs the sanitizer runtime linked first).
  if(ISOSURF_INSTALL AND ISOSURF_BUILD_CLI AND NOT ISOSURF_SANITIZE)
    add_test(NAME install COMMAND bash ${PROJECT_SOURCE_DIR}/tests/install/install.sh
             ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/tests/tmp_install)
    set_tests_properties(install PROPERTIES TIMEOUT 600)
  endif()
endif()

# The man page and the bash completion, made from the CLI's help.
include(${CMAKE_CURRENT_LIST_DIR}/cli_docs.cmake)
