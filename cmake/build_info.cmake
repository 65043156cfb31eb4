# Build-time step (cmake -P): the git commit of the source tree and whether
# it has uncommitted changes to tracked files, written with the compiler and
# flags (captured at configure time in BUILD_INFO_STATIC) into a C++ source
# file. configure_file rewrites OUT only when its content changes, so an
# unchanged tree recompiles nothing.
include(${BUILD_INFO_STATIC})
set(GIT_COMMIT "unknown")
set(GIT_DIRTY "false")
set(GIT_KNOWN "false")
find_program(GIT_EXE git)
if(GIT_EXE)
  execute_process(COMMAND ${GIT_EXE} -C ${SOURCE_DIR} rev-parse HEAD
                  OUTPUT_VARIABLE commit RESULT_VARIABLE rc OUTPUT_STRIP_TRAILING_WHITESPACE
                  ERROR_QUIET)
  if(rc EQUAL 0 AND commit)
    set(GIT_COMMIT "${commit}")
    set(GIT_KNOWN "true")
    execute_process(COMMAND ${GIT_EXE} -C ${SOURCE_DIR} status --porcelain --untracked-files=no
                    OUTPUT_VARIABLE changes RESULT_VARIABLE rc2 ERROR_QUIET)
    if(rc2 EQUAL 0 AND NOT changes STREQUAL "")
      set(GIT_DIRTY "true")
    endif()
  endif()
endif()
configure_file(${TEMPLATE} ${OUT} @ONLY)
