# embed.cmake - turns the browser viewer's page template and script
# (viewer.html, viewer.js) into C arrays at build time, so the library
# writes a self-contained page without reading any file at run time.
#   cmake -DOUT=view_assets.c -DINPUTS="a.html|b.js" -DSYMBOLS="name_a|name_b" -P embed.cmake
# Each SYMBOL becomes `const unsigned char SYMBOL[]` (the file's bytes plus a NUL)
# and `const size_t SYMBOL_size` (without the NUL).
set(code "/* Generated from src/view by src/view/embed.cmake; do not edit. */\n#include <stddef.h>\n")
string(REPLACE "|" ";" INPUTS "${INPUTS}")
string(REPLACE "|" ";" SYMBOLS "${SYMBOLS}")
list(LENGTH INPUTS count)
math(EXPR last "${count} - 1")
foreach(i RANGE ${last})
  list(GET INPUTS ${i} input)
  list(GET SYMBOLS ${i} symbol)
  file(READ ${input} text)
  if(text MATCHES "</[sS][cC][rR][iI][pP][tT]" AND input MATCHES "\\.js$")
    message(FATAL_ERROR "${input}: contains </script, which would end the page's <script>")
  endif()
  file(READ ${input} hex HEX)
  string(LENGTH "${hex}" hex_length)
  math(EXPR size "${hex_length} / 2")
  string(REGEX REPLACE "([0-9a-f][0-9a-f])" "0x\\1," bytes "${hex}")
  # Break the initialiser into lines of 16 bytes.
  string(REGEX REPLACE "((0x[0-9a-f][0-9a-f],){16})" "\\1\n" bytes "${bytes}")
  string(APPEND code "const unsigned char ${symbol}[] = {\n${bytes}0x00};\n"
                     "const size_t ${symbol}_size = ${size};\n")
endforeach()
file(WRITE ${OUT}.tmp "${code}")
file(RENAME ${OUT}.tmp ${OUT})
