# bench/CMakeLists.txt - the benchmark build (issue 4), separate from the main
# build so `make test` never needs VTK or a C++ compiler. It builds the
# library and the CLI with the main CMakeLists (no tests), bench_volume (the
# volumes run.sh writes) and, when VTK is found, vtk_flying_edges.
#   cmake -S bench -B build/bench && cmake --build build/bench
cmake_minimum_required(VERSION 3.18)
project(isosurf_bench LANGUAGES C CXX)

set(ISOSURF_BUILD_TESTS OFF CACHE BOOL "" FORCE)
add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/.. isosurf)

add_executable(bench_volume bench_volume.c)
target_link_libraries(bench_volume PRIVATE isosurf)

# The preview renderer's speed (issue 10): bench_render [N].
add_executable(bench_render bench_render.c)
target_link_libraries(bench_render PRIVATE isosurf)

# isosurf_extractor's second level against its first: bench/extractor.sh (issue 30).
add_executable(bench_extractor bench_extractor.c)
target_link_libraries(bench_extractor PRIVATE isosurf)

# One row per extraction method on one volume: bench/methods.sh (issue 5).
add_executable(methods methods.c)
target_link_libraries(methods PRIVATE isosurf m)

# Linear against cubic edge placement (issue 31): bench/accuracy.c's tables
# and bench/cubic_cost.sh's times.
add_executable(accuracy accuracy.c)
target_link_libraries(accuracy PRIVATE isosurf m)
add_executable(cubic_cost cubic_cost.c)
target_link_libraries(cubic_cost PRIVATE isosurf)

# Adaptive dual contouring against uniform dc (bench/adaptive.sh).
add_executable(bench_adaptive bench_adaptive.c hausdorff.c)
target_link_libraries(bench_adaptive PRIVATE isosurf m)

find_package(VTK COMPONENTS CommonCore CommonDataModel FiltersCore)
if(VTK_FOUND)
  set(CMAKE_CXX_STANDARD 14)
  add_executable(vtk_flying_edges vtk_flying_edges.cpp)
  target_link_libraries(vtk_flying_edges PRIVATE ${VTK_LIBRARIES})
  vtk_module_autoinit(TARGETS vtk_flying_edges MODULES ${VTK_LIBRARIES})
else()
  message(WARNING "VTK not found: vtk_flying_edges is not built (bench/setup.sh installs libvtk9-dev)")
endif()

# isosurf_mesh_decimate against meshoptimizer's meshopt_simplify (issue 6).
find_path(MESHOPTIMIZER_INCLUDE meshoptimizer.h)
find_library(MESHOPTIMIZER_LIB meshoptimizer)
if(MESHOPTIMIZER_INCLUDE AND MESHOPTIMIZER_LIB)
  add_executable(bench_decimate bench_decimate.c hausdorff.c)
  target_include_directories(bench_decimate PRIVATE ${MESHOPTIMIZER_INCLUDE})
  # libmeshoptimizer is C++: link its runtime.
  target_link_libraries(bench_decimate PRIVATE isosurf ${MESHOPTIMIZER_LIB} stdc++ m)
else()
  message(WARNING "meshoptimizer not found: bench_decimate is not built (bench/setup.sh installs libmeshoptimizer-dev)")
endif()
