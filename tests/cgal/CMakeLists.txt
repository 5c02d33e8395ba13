# tests/cgal: an independent check of `isosurf check --self-intersections`,
# CGAL's Polygon_mesh_processing::self_intersections counting the same
# meshes (test-only: libcgal-dev is header-only and brings libgmp and
# libmpfr; scripts/setup-deps installs it). Skipped with a message where
# CGAL or a C++ compiler is missing.
include(CheckLanguage)
check_language(CXX)
find_path(ISOSURF_CGAL_INCLUDE CGAL/Polygon_mesh_processing/self_intersections.h)
find_library(ISOSURF_GMP_LIB gmp)
find_library(ISOSURF_MPFR_LIB mpfr)
if(CMAKE_CXX_COMPILER AND ISOSURF_CGAL_INCLUDE AND ISOSURF_GMP_LIB AND ISOSURF_MPFR_LIB
   AND ISOSURF_BUILD_CLI)
  enable_language(CXX)
  add_executable(cgal_self_intersections cgal_self_intersections.cpp)
  set_target_properties(cgal_self_intersections PROPERTIES CXX_STANDARD 17 CXX_EXTENSIONS OFF)
  target_include_directories(cgal_self_intersections PRIVATE ${ISOSURF_CGAL_INCLUDE})
  target_compile_definitions(cgal_self_intersections PRIVATE NDEBUG)
  target_link_libraries(cgal_self_intersections PRIVATE ${ISOSURF_MPFR_LIB} ${ISOSURF_GMP_LIB})
  add_test(NAME cgal_self_intersections
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_cgal_self_intersections.sh
                   $<TARGET_FILE:isosurf_cli> $<TARGET_FILE:cgal_self_intersections>
                   ${CMAKE_CURRENT_BINARY_DIR}/tmp)
else()
  add_test(NAME cgal_self_intersections
           COMMAND sh -c "echo 'cgal_self_intersections skipped: no CGAL headers (libcgal-dev), libgmp/libmpfr or C++ compiler'; exit 77")
endif()
set_tests_properties(cgal_self_intersections PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900)
