# Writes the build's provenance header (core/provenance.cc includes it), run by
# the build at every build (CMakeLists.txt, target mubench_provenance), not only
# at configure time: a rebuild after a commit or an edit records the commit and
# the tree's state it was built from. The header is rewritten only when its
# contents change, so an unchanged tree rebuilds nothing.
#
# Inputs (-D): SOURCE_DIR, OUTPUT, BUILD_TYPE, FLAVOUR, COMPILER, FLAGS.
set(commit "unknown")
set(commit_date "")
set(dirty "")
find_package(Git QUIET)
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --short=12 HEAD WORKING_DIRECTORY ${SOURCE_DIR}
    OUTPUT_VARIABLE head RESULT_VARIABLE head_rc OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  # Only a checkout of mubench itself: a source tree inside some other
  # repository (an unpacked tarball in a git-tracked folder) has no commit.
  execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --show-toplevel WORKING_DIRECTORY ${SOURCE_DIR}
    OUTPUT_VARIABLE top RESULT_VARIABLE top_rc OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(head_rc EQUAL 0 AND top_rc EQUAL 0 AND NOT head STREQUAL "")
    file(REAL_PATH "${top}" top_real)
    file(REAL_PATH "${SOURCE_DIR}" src_real)
    if(top_real STREQUAL src_real)
      set(commit "${head}")
      execute_process(COMMAND ${GIT_EXECUTABLE} log -1 --format=%cI WORKING_DIRECTORY ${SOURCE_DIR}
        OUTPUT_VARIABLE commit_date OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
      # Tracked files changed, or files git would add (ignored ones, such as
      # build/ and out/, do not count).
      execute_process(COMMAND ${GIT_EXECUTABLE} status --porcelain WORKING_DIRECTORY ${SOURCE_DIR}
        OUTPUT_VARIABLE status RESULT_VARIABLE status_rc ERROR_QUIET)
      if(NOT status_rc EQUAL 0 OR NOT status STREQUAL "")
        set(dirty "-dirty")
      endif()
    endif()
  endif()
endif()

# C string literals: backslashes and quotes escaped.
function(c_literal out value)
  string(REPLACE "\\" "\\\\" value "${value}")
  string(REPLACE "\"" "\\\"" value "${value}")
  set(${out} "\"${value}\"" PARENT_SCOPE)
endfunction()
c_literal(l_commit "${commit}${dirty}")
c_literal(l_date "${commit_date}")
c_literal(l_type "${BUILD_TYPE}")
c_literal(l_flavour "${FLAVOUR}")
c_literal(l_compiler "${COMPILER}")
string(STRIP "${FLAGS}" FLAGS)
string(REGEX REPLACE "  +" " " FLAGS "${FLAGS}")
c_literal(l_flags "${FLAGS}")
set(text "#pragma once
// Generated at build time by cmake/provenance.cmake; do not edit.
#define MUBENCH_PROVENANCE_COMMIT ${l_commit}
#define MUBENCH_PROVENANCE_COMMIT_DATE ${l_date}
#define MUBENCH_PROVENANCE_BUILD_TYPE ${l_type}
#define MUBENCH_PROVENANCE_FLAVOUR ${l_flavour}
#define MUBENCH_PROVENANCE_COMPILER ${l_compiler}
#define MUBENCH_PROVENANCE_FLAGS ${l_flags}
")
set(old "")
if(EXISTS "${OUTPUT}")
  file(READ "${OUTPUT}" old)
endif()
if(NOT old STREQUAL text)
  file(WRITE "${OUTPUT}" "${text}")
endif()
