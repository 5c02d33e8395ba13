cmake_minimum_required(VERSION 3.18)
include(cmake/version.cmake) # ISOSURF_VERSION, from include/isosurf.h
project(isosurf VERSION ${ISOSURF_VERSION} LANGUAGES C)

option(ISOSURF_BUILD_TESTS "Build the tests" ON)
option(ISOSURF_BUILD_CLI "Build the isosurf command-line tool" ON)
option(ISOSURF_OPENMP "Use OpenMP threads when available" ON)
option(ISOSURF_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(ISOSURF_BUILD_PYTHON "Build the Python module when python3 with numpy headers is found" ON)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
set(CMAKE_C_FLAGS_RELWITHDEBINFO "-O2 -g")

add_compile_options(-Wall -Wextra -Wshadow -Wno-unused-parameter)
add_compile_definitions(_POSIX_C_SOURCE=200809L)
if(ISOSURF_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(ZLIB REQUIRED)
find_package(PNG REQUIRED) # isosurf_write_png (src/render)
# TIFF stacks (src/io/volume/tiff.c); without libtiff, reading a TIFF is UNSUPPORTED.
find_package(TIFF)
include(cmake/dcmtk.cmake)
if(ISOSURF_OPENMP)
  find_package(OpenMP COMPONENTS C)
endif()
# C11 threads: the writer and flusher of src/io/mesh/mesh_stream.c.
set(THREADS_PREFER_PTHREAD_FLAG ON)
find_package(Threads REQUIRED)

# The library: one source file per algorithm, grouped by stage (DESIGN.md).
file(GLOB ISOSURF_SOURCES CONFIGURE_DEPENDS
  src/core/*.c src/extract/*.c src/mesh/*.c src/analyze/*.c src/io/*/*.c src/fields/*.c
  src/render/*.c src/view/*.c src/unstructured/*.c)
add_library(isosurf STATIC ${ISOSURF_SOURCES})
# The browser viewer's page and script (src/view), compiled in as C arrays.
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/view_assets.c
  COMMAND ${CMAKE_COMMAND} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/view_assets.c
          "-DINPUTS=${PROJECT_SOURCE_DIR}/src/view/viewer.html|${PROJECT_SOURCE_DIR}/src/view/viewer.js|${PROJECT_SOURCE_DIR}/src/view/volume_view.html|${PROJECT_SOURCE_DIR}/src/view/volume_view.js"
          "-DSYMBOLS=isosurf__view_template|isosurf__view_script|isosurf__view_volume_template|isosurf__view_volume_script"
          -P ${PROJECT_SOURCE_DIR}/src/view/embed.cmake
  DEPENDS src/view/embed.cmake src/view/viewer.html src/view/viewer.js src/view/volume_view.html
          src/view/volume_view.js VERBATIM)
target_sources(isosurf PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/view_assets.c)
# The extraction core as WebAssembly for the page of a volume (wasm/wasm.cmake:
# built with emcc where it is found, else an empty module and a message).
include(wasm/wasm.cmake)
target_sources(isosurf PRIVATE ${ISOSURF_VIEW_WASM_C})
# The extraction loops are written to vectorise (mask and column-code passes);
# -O3 lets gcc do it (and unrolls the quadric arithmetic of decimate.c);
# -fno-math-errno -fno-trapping-math let it vectorise sqrt and selects
# (nothing here reads errno or the FP flags; no value changes).
# Sanitizer builds keep their own flags.
if(NOT ISOSURF_SANITIZE)
  file(GLOB ISOSURF_HOT_SOURCES CONFIGURE_DEPENDS src/extract/*.c src/mesh/decimate*.c)
  set_source_files_properties(${ISOSURF_HOT_SOURCES} PROPERTIES COMPILE_OPTIONS "-O3;-fno-math-errno;-fno-trapping-math")
endif()
target_include_directories(isosurf PUBLIC include
                           PRIVATE src/core src/io/common src/io/volume src/io/mesh)
target_link_libraries(isosurf PRIVATE ZLIB::ZLIB PNG::PNG m)
target_link_libraries(isosurf PUBLIC Threads::Threads)
set_target_properties(isosurf PROPERTIES POSITION_INDEPENDENT_CODE ON)
if(OpenMP_C_FOUND)
  target_link_libraries(isosurf PUBLIC OpenMP::OpenMP_C)
endif()
# Link consumers against zlib and libm too (static library).
target_link_libraries(isosurf INTERFACE ZLIB::ZLIB PNG::PNG m)
if(TIFF_FOUND)
  # libtiff is loaded on the first TIFF read, by the SONAME of the library
  # found here (src/io/volume/tiff_lib.c), so that other runs never load it and
  # the codecs it pulls in; linked as before where no SONAME can be read.
  target_compile_definitions(isosurf PRIVATE ISOSURF_HAVE_TIFF=1)
  target_include_directories(isosurf PRIVATE ${TIFF_INCLUDE_DIRS})
  set(ISOSURF_TIFF_SONAME "")
  set(_isosurf_tiff_file "${TIFF_LIBRARY_RELEASE}")
  if(NOT _isosurf_tiff_file)
    set(_isosurf_tiff_file "${TIFF_LIBRARY}")
  endif()
  if(CMAKE_OBJDUMP AND EXISTS "${_isosurf_tiff_file}")
    execute_process(COMMAND ${CMAKE_OBJDUMP} -p "${_isosurf_tiff_file}"
                    OUTPUT_VARIABLE _isosurf_tiff_dump ERROR_QUIET)
    if(_isosurf_tiff_dump MATCHES "SONAME +([^ \t\r\n]+)")
      set(ISOSURF_TIFF_SONAME "${CMAKE_MATCH_1}")
    endif()
  endif()
  if(ISOSURF_TIFF_SONAME)
    target_compile_definitions(isosurf PRIVATE ISOSURF_TIFF_SONAME="${ISOSURF_TIFF_SONAME}")
    target_link_libraries(isosurf PUBLIC ${CMAKE_DL_LIBS})
    message(STATUS "isosurf: TIFF through ${ISOSURF_TIFF_SONAME}, loaded on the first TIFF read")
  else()
    target_compile_definitions(isosurf PRIVATE ISOSURF_TIFF_LINKED=1)
    target_link_libraries(isosurf PUBLIC TIFF::TIFF)
  endif()
endif()
# libhdf5 and libnetcdf are loaded on the first HDF5, NetCDF or Zarr read
# (src/io/volume/hdf5_lib.c, netcdf_lib.c): nothing to find at build time.
target_link_libraries(isosurf PUBLIC ${CMAKE_DL_LIBS})
if(ISOSURF_DICOM_FOUND)
  # DCMTK lives in a module of its own, loaded on the first DICOM read
  # (src/io/volume/dicom_module.c), so that other runs never load it (about 5 ms
  # of every start). It is put beside the CLI, which looks there first.
  add_library(isosurf_dicom MODULE src/io/volume/dicom_adapter.cpp)
  target_include_directories(isosurf_dicom PRIVATE include src/core src/io/volume
                                                 ${ISOSURF_DCMTK_INCLUDE_DIR})
  target_link_libraries(isosurf_dicom PRIVATE ${ISOSURF_DCMTK_LIBRARIES})
  set_target_properties(isosurf_dicom PROPERTIES
    LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} CXX_VISIBILITY_PRESET hidden)
  target_compile_definitions(isosurf PRIVATE ISOSURF_HAVE_DICOM=1
    ISOSURF_DICOM_MODULE_PATH="$<TARGET_FILE:isosurf_dicom>")
  target_link_libraries(isosurf PUBLIC ${CMAKE_DL_LIBS})
  add_dependencies(isosurf isosurf_dicom)
endif()

if(ISOSURF_BUILD_CLI)
  file(GLOB ISOSURF_CLI_SOURCES CONFIGURE_DEPENDS tools/isosurf/*.c)
  add_executable(isosurf_cli ${ISOSURF_CLI_SOURCES})
  set_target_properties(isosurf_cli PROPERTIES OUTPUT_NAME isosurf)
  target_link_libraries(isosurf_cli PRIVATE isosurf)
endif()

if(ISOSURF_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# isosurf-mpi and libisosurf_mpi (issue 25), where CMake finds MPI; the core
# library stays free of MPI.
option(ISOSURF_BUILD_MPI "Build isosurf-mpi when MPI is found" ON)
if(ISOSURF_BUILD_MPI AND ISOSURF_BUILD_CLI)
  add_subdirectory(tools/isosurf-mpi)
endif()

# The Python module (python/); not in sanitizer builds, whose library an
# unsanitized python3 cannot load.
if(ISOSURF_BUILD_PYTHON AND NOT ISOSURF_SANITIZE)
  add_subdirectory(python)
endif()

# Install rules, the shared library, isosurf.pc and the CMake package, with
# their tests (issue 29): all in cmake/install.cmake.
include(cmake/install.cmake)
