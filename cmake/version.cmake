# SPDX-License-Identifier: GPL-3.0-or-later
# Writes the version header (src/base/version.h.in) with the current `git describe` revision. Run at
# configure time and, through the ts_version target, at every build, so that an incremental build
# after a commit or an edit does not report an older revision. configure_file rewrites the header
# only when its text changes, so nothing recompiles unless the revision did.
# Inputs: SRC (source tree), DST (header), PROJECT_VERSION, GIT_EXECUTABLE (may be empty).
set(TS_GIT_REVISION "unknown")
if(GIT_EXECUTABLE AND EXISTS "${SRC}/.git")
  execute_process(COMMAND ${GIT_EXECUTABLE} describe --always --dirty --tags
                  WORKING_DIRECTORY ${SRC}
                  OUTPUT_VARIABLE rev OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(rev)
    set(TS_GIT_REVISION "${rev}")
  endif()
endif()
configure_file(${SRC}/src/base/version.h.in ${DST} @ONLY)
