# The libFuzzer targets (issue 7): a project of its own, configured with
# clang, that builds the library sources with the fuzzer's coverage hooks
# and AddressSanitizer + UBSan, and one program per fuzz/fuzz_*.c.
#   cmake -S fuzz -B build-fuzz -DCMAKE_C_COMPILER=clang && cmake --build build-fuzz
# `make fuzz` does this and runs every target (see the Makefile).
cmake_minimum_required(VERSION 3.18)
project(isosurf_fuzz LANGUAGES C)

if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "the fuzz targets need clang (libFuzzer): -DCMAKE_C_COMPILER=clang")
endif()
set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(ISOSURF_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/..)
set(FUZZ_SANITIZERS "address,undefined")
add_compile_options(-O1 -g -fno-omit-frame-pointer -fsanitize=${FUZZ_SANITIZERS}
                    -fno-sanitize-recover=undefined -Wall -Wextra -Wno-unused-parameter)
add_compile_definitions(_POSIX_C_SOURCE=200809L)

find_package(ZLIB REQUIRED)
find_package(TIFF)
# DICOM: the one C++ file (src/io/volume/dicom_adapter.cpp) builds with clang++ and
# the same instrumentation; DCMTK itself is not instrumented.
if(NOT CMAKE_CXX_COMPILER)
  set(CMAKE_CXX_COMPILER clang++)
endif()
include(${ISOSURF_ROOT}/cmake/dcmtk.cmake)

# The library, serial (no OpenMP), with coverage hooks but no fuzzer main.
file(GLOB ISOSURF_SOURCES CONFIGURE_DEPENDS
  ${ISOSURF_ROOT}/src/core/*.c ${ISOSURF_ROOT}/src/extract/*.c ${ISOSURF_ROOT}/src/mesh/*.c
  ${ISOSURF_ROOT}/src/analyze/*.c ${ISOSURF_ROOT}/src/io/*/*.c ${ISOSURF_ROOT}/src/fields/*.c
  ${ISOSURF_ROOT}/src/unstructured/*.c)
add_library(isosurf_fuzzlib STATIC ${ISOSURF_SOURCES})
target_compile_options(isosurf_fuzzlib PRIVATE -fsanitize=fuzzer-no-link)
target_include_directories(isosurf_fuzzlib PUBLIC ${ISOSURF_ROOT}/include
                                                  ${ISOSURF_ROOT}/src/core ${ISOSURF_ROOT}/src/io/common
                                                  ${ISOSURF_ROOT}/src/io/volume ${ISOSURF_ROOT}/src/io/mesh)
target_link_libraries(isosurf_fuzzlib PUBLIC ZLIB::ZLIB m)
if(TIFF_FOUND)
  target_compile_definitions(isosurf_fuzzlib PRIVATE ISOSURF_HAVE_TIFF=1 ISOSURF_TIFF_LINKED=1)
  target_link_libraries(isosurf_fuzzlib PUBLIC TIFF::TIFF)
endif()
if(ISOSURF_DICOM_FOUND)
  target_sources(isosurf_fuzzlib PRIVATE ${ISOSURF_ROOT}/src/io/volume/dicom_adapter.cpp)
  # Linked in, not loaded as the module (src/io/volume/dicom_module.c).
  target_compile_definitions(isosurf_fuzzlib PRIVATE ISOSURF_HAVE_DICOM=1 ISOSURF_DICOM_STATIC=1)
  target_include_directories(isosurf_fuzzlib PRIVATE ${ISOSURF_DCMTK_INCLUDE_DIR})
  target_link_libraries(isosurf_fuzzlib PUBLIC ${ISOSURF_DCMTK_LIBRARIES})
endif()

file(GLOB FUZZ_TARGETS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.c)
foreach(src ${FUZZ_TARGETS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,${FUZZ_SANITIZERS})
  target_link_libraries(${name} PRIVATE isosurf_fuzzlib)
endforeach()
