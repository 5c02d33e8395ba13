# isosurf-mpi: distributed extraction on MPI (issue 25). libisosurf_mpi
# (src/mpi, include/isosurf_mpi.h) holds the collective steps; the tool
# parses the options and runs them. Built only where MPI is found.
find_package(MPI COMPONENTS C)
if(NOT MPI_C_FOUND)
  message(STATUS "isosurf-mpi: MPI not found; not built (scripts/setup-deps installs Open MPI)")
  return()
endif()

file(GLOB ISOSURF_MPI_LIB_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/mpi/*.c)
add_library(isosurf_mpi STATIC ${ISOSURF_MPI_LIB_SOURCES})
target_include_directories(isosurf_mpi PUBLIC ${PROJECT_SOURCE_DIR}/include)
# union_find.h (header-only, static inline): mpi_check.c's join count
target_include_directories(isosurf_mpi PRIVATE ${PROJECT_SOURCE_DIR}/src/core)
target_link_libraries(isosurf_mpi PUBLIC isosurf MPI::MPI_C)

file(GLOB ISOSURF_MPI_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
# --check prints the report as `isosurf extract --check` does: its files.
add_executable(isosurf_mpi_cli ${ISOSURF_MPI_CLI_SOURCES}
               ${PROJECT_SOURCE_DIR}/tools/isosurf/check_report.c
               ${PROJECT_SOURCE_DIR}/tools/isosurf/json.c)
target_include_directories(isosurf_mpi_cli PRIVATE ${PROJECT_SOURCE_DIR}/tools/isosurf)
# No build RPATH of CMake's: Open MPI's link flags carry their own RUNPATH
# (its lib folder), which `cmake --install` could not rewrite; the program
# links nothing else from the build tree (libisosurf is static).
set_target_properties(isosurf_mpi_cli PROPERTIES OUTPUT_NAME isosurf-mpi
                      RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR} SKIP_BUILD_RPATH ON)
target_link_libraries(isosurf_mpi_cli PRIVATE isosurf_mpi)

# tests/mpi/test_*.sh: mpirun -n 1, 2, 3, 4, 7 against `isosurf extract`.
if(ISOSURF_BUILD_TESTS)
  file(GLOB ISOSURF_MPI_TESTS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/mpi/test_*.sh)
  foreach(script ${ISOSURF_MPI_TESTS})
    get_filename_component(name ${script} NAME_WE)
    # the installed library is used without the sanitizer runtime
    if(name STREQUAL "test_install" AND (ISOSURF_SANITIZE OR NOT ISOSURF_INSTALL))
      continue()
    endif()
    add_test(NAME mpi_${name}
             COMMAND bash ${script} $<TARGET_FILE:isosurf_mpi_cli> $<TARGET_FILE:isosurf_cli>
                     ${MPIEXEC_EXECUTABLE} ${PROJECT_BINARY_DIR}/tests/tmp_mpi_${name})
  endforeach()
endif()
