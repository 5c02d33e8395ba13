# A user's project against an installed isosurf (tests/install/install.sh):
# find_package gives isosurf::isosurf (static) and isosurf::isosurf_shared.
cmake_minimum_required(VERSION 3.18)
project(isosurf_consumer LANGUAGES C)
find_package(isosurf 0.1 REQUIRED)
add_executable(consumer_static ../consumer.c)
target_link_libraries(consumer_static PRIVATE isosurf::isosurf)
add_executable(consumer_shared ../consumer.c)
target_link_libraries(consumer_shared PRIVATE isosurf::isosurf_shared)
