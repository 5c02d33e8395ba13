# DCMTK for the DICOM reader (src/io/volume/dicom.c through
# src/io/volume/dicom_adapter.cpp, the one C++ file of the library). Sets ISOSURF_DICOM_FOUND,
# ISOSURF_DCMTK_INCLUDE_DIR and ISOSURF_DCMTK_LIBRARIES, and enables C++ when
# found. Debian: libdcmtk-dev. Without it, reading DICOM is UNSUPPORTED.
option(ISOSURF_DICOM "Read DICOM series when DCMTK is found" ON)
set(ISOSURF_DICOM_FOUND OFF)
if(ISOSURF_DICOM)
  find_path(ISOSURF_DCMTK_INCLUDE_DIR dcmtk/dcmjpls/djdecode.h)
  set(ISOSURF_DCMTK_LIBRARIES "")
  set(ISOSURF_DICOM_FOUND ON)
  foreach(lib dcmjpls dcmjpeg dcmdata oflog ofstd)
    find_library(ISOSURF_DCMTK_LIB_${lib} ${lib})
    if(NOT ISOSURF_DCMTK_LIB_${lib})
      set(ISOSURF_DICOM_FOUND OFF)
    endif()
    list(APPEND ISOSURF_DCMTK_LIBRARIES ${ISOSURF_DCMTK_LIB_${lib}})
  endforeach()
  if(NOT ISOSURF_DCMTK_INCLUDE_DIR)
    set(ISOSURF_DICOM_FOUND OFF)
  endif()
endif()
if(ISOSURF_DICOM_FOUND)
  enable_language(CXX)
  set(CMAKE_CXX_STANDARD 17) # DCMTK 3.6.7 in Debian 12 is built for C++17
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  message(STATUS "isosurf: DICOM through DCMTK (${ISOSURF_DCMTK_INCLUDE_DIR})")
else()
  message(STATUS "isosurf: no DCMTK (libdcmtk-dev): reading DICOM is unsupported")
endif()
