# The man page isosurf(1) and the bash completion, made at build time from
# the CLI's own help (cmake/install/man_page.sh, completion.sh: they run the
# built tool), installed to share/man/man1 and
# share/bash-completion/completions; tests/install/man_page.sh and
# completion.sh check them. Included by cmake/install.cmake.
if(NOT ISOSURF_BUILD_CLI)
  return()
endif()
set(ISOSURF_MAN_PAGE ${CMAKE_BINARY_DIR}/isosurf.1)
set(ISOSURF_COMPLETION ${CMAKE_BINARY_DIR}/isosurf.bash-completion)
add_custom_command(OUTPUT ${ISOSURF_MAN_PAGE}
  COMMAND bash ${PROJECT_SOURCE_DIR}/cmake/install/man_page.sh $<TARGET_FILE:isosurf_cli>
          ${ISOSURF_MAN_PAGE}
  DEPENDS isosurf_cli ${PROJECT_SOURCE_DIR}/cmake/install/man_page.sh VERBATIM)
add_custom_command(OUTPUT ${ISOSURF_COMPLETION}
  COMMAND bash ${PROJECT_SOURCE_DIR}/cmake/install/completion.sh $<TARGET_FILE:isosurf_cli>
          ${ISOSURF_COMPLETION}
  DEPENDS isosurf_cli ${PROJECT_SOURCE_DIR}/cmake/install/completion.sh VERBATIM)
add_custom_target(isosurf_cli_docs ALL DEPENDS ${ISOSURF_MAN_PAGE} ${ISOSURF_COMPLETION})

if(ISOSURF_INSTALL)
  install(FILES ${ISOSURF_MAN_PAGE} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
  install(FILES ${ISOSURF_COMPLETION} RENAME isosurf
          DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions)
endif()

if(ISOSURF_BUILD_TESTS)
  # It renders (man -l, groff or mandoc) and shows every command and option
  # of the help pages.
  add_test(NAME man_page COMMAND bash ${PROJECT_SOURCE_DIR}/tests/install/man_page.sh
           ${ISOSURF_MAN_PAGE} $<TARGET_FILE:isosurf_cli>)
  # Completing "isosurf ex", "isosurf extract --thr", "-m m", "gen:to", ...
  add_test(NAME bash_completion COMMAND bash ${PROJECT_SOURCE_DIR}/tests/install/completion.sh
           ${ISOSURF_COMPLETION} $<TARGET_FILE:isosurf_cli>)
endif()
