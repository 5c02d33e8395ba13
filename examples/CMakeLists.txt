# The examples, built against an installed isosurf:
#     cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=PREFIX
cmake_minimum_required(VERSION 3.18)
project(isosurf_examples LANGUAGES C)
find_package(isosurf 0.1 REQUIRED)
foreach(example nifti_to_ply smooth_decimate stream_raw)
  add_executable(${example} ${example}.c)
  target_link_libraries(${example} PRIVATE isosurf::isosurf)
endforeach()
