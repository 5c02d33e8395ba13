# One self-contained program per tests/test_*.c, one ctest each.
find_package(Threads REQUIRED) # test_concurrency runs pthreads
file(GLOB ISOSURF_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.c)
foreach(src ${ISOSURF_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  # Tests may reach internal headers to test internals (e.g. the case table).
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src/core
                                             ${PROJECT_SOURCE_DIR}/src/extract
                                             ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE isosurf Threads::Threads)
  if(TIFF_FOUND)
    target_compile_definitions(${name} PRIVATE ISOSURF_HAVE_TIFF=1)
  endif()
  if(ISOSURF_DICOM_FOUND) # test_dicom_read runs tests/dicom/make_series.py
    target_compile_definitions(${name} PRIVATE ISOSURF_HAVE_DICOM=1
                                               ISOSURF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endif()
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES
    ENVIRONMENT "ISOSURF_TEST_TMP=${CMAKE_CURRENT_BINARY_DIR}/tmp_${name}")
endforeach()

# test_volume_tiff writes its stacks with libtiff (the library loads its own
# on the first read: src/io/volume/tiff_lib.c) and asks tiff_lib.h whether it did.
if(TIFF_FOUND)
  target_link_libraries(test_volume_tiff PRIVATE TIFF::TIFF)
  target_include_directories(test_volume_tiff PRIVATE ${PROJECT_SOURCE_DIR}/src/io/volume)
endif()

# test_mesh_stream sets the stream writer's small-chunk flag (mesh_formats.h).
target_include_directories(test_mesh_stream PRIVATE ${PROJECT_SOURCE_DIR}/src/io/common
                                                ${PROJECT_SOURCE_DIR}/src/io/mesh)

# test_dicom_series tests the DICOM slice rules through their internal header;
# test_dicom_read asks it whether the DICOM module is loaded.
target_include_directories(test_dicom_series PRIVATE ${PROJECT_SOURCE_DIR}/src/io/volume)
target_include_directories(test_dicom_read PRIVATE ${PROJECT_SOURCE_DIR}/src/io/volume)

# Every global symbol of the library is public (declared in include/) or
# carries the private prefix isosurf__.
add_test(NAME library_symbols COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/library_symbols.sh
                                      $<TARGET_FILE:isosurf> ${PROJECT_SOURCE_DIR}/include)

# CLI tests: shell scripts run against the built tool.
if(ISOSURF_BUILD_CLI)
  file(GLOB ISOSURF_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_*.sh)
  foreach(script ${ISOSURF_CLI_TESTS})
    get_filename_component(name ${script} NAME_WE)
    add_test(NAME cli_${name} COMMAND bash ${script} $<TARGET_FILE:isosurf_cli>
                                     ${CMAKE_CURRENT_BINARY_DIR}/tmp_cli_${name})
  endforeach()
endif()

# Readers of scientific containers (issue 26): shell scripts with files written
# at test time by h5py, netCDF4, zarr, segyio; skipped (77) where Python lacks them.
if(ISOSURF_BUILD_CLI)
  file(GLOB ISOSURF_FORMATS_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/formats/test_*.sh)
  foreach(script ${ISOSURF_FORMATS_TESTS})
    get_filename_component(name ${script} NAME_WE)
    add_test(NAME formats_${name} COMMAND bash ${script} $<TARGET_FILE:isosurf_cli>
                                         ${CMAKE_CURRENT_BINARY_DIR}/tmp_formats_${name})
    set_tests_properties(formats_${name} PROPERTIES SKIP_RETURN_CODE 77)
  endforeach()
endif()

# The browser viewer (isosurf view) in headless Chromium (tests/browser/):
# skipped with a message, not as root, when node, chromium or playwright-core
# is missing (scripts/setup-deps installs them).
if(ISOSURF_BUILD_CLI)
  add_test(NAME browser_view COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/browser/run.sh
                                     $<TARGET_FILE:isosurf_cli>
                                     ${CMAKE_CURRENT_BINARY_DIR}/tmp_browser_view)
  set_tests_properties(browser_view PROPERTIES SKIP_RETURN_CODE 77)
  # The page of a volume (isosurf view VOLUME) against the CLI's meshes: it
  # needs the WebAssembly core, built where emcc was found (wasm/wasm.cmake).
  if(ISOSURF_HAVE_WASM)
    add_test(NAME browser_volume_view COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/browser/run.sh
                                              $<TARGET_FILE:isosurf_cli>
                                              ${CMAKE_CURRENT_BINARY_DIR}/tmp_browser_volume_view)
    set_tests_properties(browser_volume_view PROPERTIES SKIP_RETURN_CODE 77
                         ENVIRONMENT "ISOSURF_BROWSER_TEST=test_volume_view.js")
  else()
    add_test(NAME browser_volume_view
             COMMAND sh -c "echo 'SKIP: no emcc when this tree was configured: no WebAssembly core for isosurf view VOLUME (scripts/setup-deps installs emscripten)'; exit 77")
    set_tests_properties(browser_volume_view PROPERTIES SKIP_RETURN_CODE 77)
  endif()
endif()

# Fuzz replays: every fuzz target (fuzz/fuzz_*.c), built without libFuzzer,
# runs its seed corpus and every crash the fuzzers found (fuzz_regressions/).
file(GLOB ISOSURF_FUZZ_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/fuzz/fuzz_*.c)
foreach(src ${ISOSURF_FUZZ_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  string(REGEX REPLACE "^fuzz_" "" target ${name})
  add_executable(replay_${name} ${src} ${PROJECT_SOURCE_DIR}/fuzz/replay_main.c)
  target_include_directories(replay_${name} PRIVATE ${PROJECT_SOURCE_DIR}/src/core
                                                    ${PROJECT_SOURCE_DIR}/src/io/common
                                                    ${PROJECT_SOURCE_DIR}/src/io/volume
                                                    ${PROJECT_SOURCE_DIR}/src/io/mesh)
  target_link_libraries(replay_${name} PRIVATE isosurf)
  add_test(NAME replay_${name} COMMAND replay_${name} ${PROJECT_SOURCE_DIR}/fuzz/corpus/${target}
                                       ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_regressions/${target})
  set_tests_properties(replay_${name} PROPERTIES ENVIRONMENT "TMPDIR=${CMAKE_CURRENT_BINARY_DIR}")
endforeach()
# CGAL counts the same self-intersections as `isosurf check` (issue 28).
add_subdirectory(cgal)

# Unstructured grids (issue 27): C tests in tests/unstructured/, and its CLI
# scripts, which make meshes with gmsh and meshio and compare with VTK
# (skipped with a message where python3 lacks them; scripts/setup-deps
# installs them).
file(GLOB ISOSURF_UNSTRUCTURED_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unstructured/test_*.c)
foreach(src ${ISOSURF_UNSTRUCTURED_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src/core ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE isosurf)
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES
    ENVIRONMENT "ISOSURF_TEST_TMP=${CMAKE_CURRENT_BINARY_DIR}/tmp_${name}")
endforeach()
if(ISOSURF_BUILD_CLI)
  file(GLOB ISOSURF_UNSTRUCTURED_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unstructured/test_*.sh)
  foreach(script ${ISOSURF_UNSTRUCTURED_CLI_TESTS})
    get_filename_component(name ${script} NAME_WE)
    add_test(NAME cli_${name} COMMAND bash ${script} $<TARGET_FILE:isosurf_cli>
                                     ${CMAKE_CURRENT_BINARY_DIR}/tmp_cli_${name})
  endforeach()
endif()
