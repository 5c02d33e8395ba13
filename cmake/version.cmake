# The version lives in one place, include/isosurf.h (ISOSURF_VERSION_MAJOR,
# _MINOR, _PATCH); included before project() to give it PROJECT_VERSION.
# tests/install/version.sh checks the string, the CLI and Python agree.
file(STRINGS ${CMAKE_CURRENT_LIST_DIR}/../include/isosurf.h _isosurf_version_lines
     REGEX "^#define ISOSURF_VERSION_(MAJOR|MINOR|PATCH) +[0-9]+")
foreach(_part MAJOR MINOR PATCH)
  string(REGEX MATCH "ISOSURF_VERSION_${_part} +([0-9]+)" _match "${_isosurf_version_lines}")
  if(NOT _match)
    message(FATAL_ERROR "include/isosurf.h: no ISOSURF_VERSION_${_part}")
  endif()
  set(ISOSURF_VERSION_${_part} ${CMAKE_MATCH_1})
endforeach()
set(ISOSURF_VERSION "${ISOSURF_VERSION_MAJOR}.${ISOSURF_VERSION_MINOR}.${ISOSURF_VERSION_PATCH}")
