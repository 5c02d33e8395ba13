# wasm.cmake - the extraction core compiled to WebAssembly (issue 30), for the
# page of `isosurf view VOLUME` (src/view/volume_view.c), included by the top
# CMakeLists.txt. With emcc (Debian's emscripten; scripts/setup-deps installs
# it) the library's own C for extraction, world coordinates and the PLY/GLB
# writers, and wasm/isosurf_wasm.c's entry points, become one script with the
# module inside (-sSINGLE_FILE: the page works from file:// with no fetch),
# compiled into the library as the C array isosurf__view_wasm by
# src/view/embed.cmake. Without emcc the array is empty and the library says
# so when asked for such a page (UNSUPPORTED).
#
# Debian's emscripten ships its libc prebuilt in its (frozen) cache, so
# nothing is built into a cache on the first run; NODE_PATH lets its
# compiler find acorn. No emscripten port (zlib) is used: the page inflates
# the samples with the browser's DecompressionStream.
find_program(ISOSURF_EMCC emcc)
set(ISOSURF_VIEW_WASM_C ${CMAKE_CURRENT_BINARY_DIR}/view_wasm.c)
if(ISOSURF_EMCC)
  set(wasm_dir ${PROJECT_SOURCE_DIR})
  # What the core needs: extraction (src/extract: the x86 SIMD files compile
  # to nothing off x86), core, the world map, the mesh writers and the
  # atomic output they write through (the mesh format table names the
  # readers too, so their text parsers come along). No volume readers, png,
  # zlib or threads.
  file(GLOB ISOSURF_WASM_SOURCES CONFIGURE_DEPENDS
    ${wasm_dir}/src/core/*.c ${wasm_dir}/src/extract/*.c ${wasm_dir}/src/io/mesh/*.c)
  list(FILTER ISOSURF_WASM_SOURCES EXCLUDE REGEX "mesh_stream\\.c$")
  list(APPEND ISOSURF_WASM_SOURCES ${wasm_dir}/src/mesh/world.c
       ${wasm_dir}/src/io/common/file_io.c ${wasm_dir}/src/io/common/out_buffer.c
       ${wasm_dir}/src/io/common/text_tokens.c ${wasm_dir}/src/io/common/text_values.c
       ${wasm_dir}/wasm/isosurf_wasm.c)
  file(GLOB ISOSURF_WASM_HEADERS CONFIGURE_DEPENDS ${wasm_dir}/include/*.h
       ${wasm_dir}/src/core/*.h ${wasm_dir}/src/extract/*.h ${wasm_dir}/src/io/mesh/*.h
       ${wasm_dir}/src/io/common/*.h ${wasm_dir}/src/io/volume/volume_formats.h)
  # The text parsers' header reaches gzip.h, which declares its readers
  # with zlib's types: zlib.h and zconf.h are copied beside the build (the
  # declarations only; no zlib function is called or linked in the module).
  set(wasm_zlib ${CMAKE_CURRENT_BINARY_DIR}/wasm/zlib-headers)
  foreach(h zlib.h zconf.h)
    configure_file(${ZLIB_INCLUDE_DIRS}/${h} ${wasm_zlib}/${h} COPYONLY)
  endforeach()
  set(ISOSURF_WASM_JS ${CMAKE_CURRENT_BINARY_DIR}/wasm/isosurf_wasm.js)
  set(wasm_exports _malloc,_free,_iso_error,_iso_volume,_iso_extract,_iso_vertex_count,_iso_triangle_count,_iso_positions,_iso_normals,_iso_indices,_iso_write)
  add_custom_command(OUTPUT ${ISOSURF_WASM_JS}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/wasm
    COMMAND ${CMAKE_COMMAND} -E env NODE_PATH=/usr/share/nodejs
            ${ISOSURF_EMCC} -O3 -DNDEBUG -msimd128 -std=c11 -fno-math-errno
            -I${wasm_dir}/include -I${wasm_dir}/src/core -I${wasm_dir}/src/extract
            -I${wasm_dir}/src/io/common -I${wasm_dir}/src/io/mesh -I${wasm_dir}/src/io/volume -I${wasm_zlib}
            ${ISOSURF_WASM_SOURCES} -o ${ISOSURF_WASM_JS}
            -sSINGLE_FILE=1 -sMODULARIZE=1 -sEXPORT_NAME=IsosurfWasm -sENVIRONMENT=web,node
            -sALLOW_MEMORY_GROWTH=1 -sMAXIMUM_MEMORY=4GB -sEXPORTED_FUNCTIONS=${wasm_exports}
            -sEXPORTED_RUNTIME_METHODS=FS,UTF8ToString
    DEPENDS ${ISOSURF_WASM_SOURCES} ${ISOSURF_WASM_HEADERS} ${wasm_dir}/wasm/wasm.cmake
    COMMENT "emcc: the extraction core as WebAssembly (wasm/isosurf_wasm.js)" VERBATIM)
  add_custom_command(OUTPUT ${ISOSURF_VIEW_WASM_C}
    COMMAND ${CMAKE_COMMAND} -DOUT=${ISOSURF_VIEW_WASM_C} -DINPUTS=${ISOSURF_WASM_JS}
            -DSYMBOLS=isosurf__view_wasm -P ${wasm_dir}/src/view/embed.cmake
    DEPENDS ${ISOSURF_WASM_JS} ${wasm_dir}/src/view/embed.cmake VERBATIM)
  set(ISOSURF_HAVE_WASM ON)
else()
  message(STATUS "isosurf: emcc not found: no WebAssembly core, `isosurf view VOLUME` "
                 "refuses (install emscripten: scripts/setup-deps)")
  file(WRITE ${ISOSURF_VIEW_WASM_C}.tmp
       "/* No emcc at configure time: no WebAssembly core (wasm/wasm.cmake). */\n"
       "#include <stddef.h>\nconst unsigned char isosurf__view_wasm[] = {0};\n"
       "const size_t isosurf__view_wasm_size = 0;\n")
  file(COPY_FILE ${ISOSURF_VIEW_WASM_C}.tmp ${ISOSURF_VIEW_WASM_C} ONLY_IF_DIFFERENT)
  set(ISOSURF_HAVE_WASM OFF)
endif()
