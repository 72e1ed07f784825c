# Writes OUT, a source file that returns the git revision of SRC ("-dirty" when tracked files
# differ from it), at build time, so that run.json and --version name the sources a binary was
# built from, also after a pull without a new configure. The file is rewritten only when its
# content changes, so that an unchanged revision rebuilds nothing.
execute_process(COMMAND git rev-parse --short HEAD WORKING_DIRECTORY ${SRC}
                OUTPUT_VARIABLE rev OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT rev)
  set(rev "unknown")
else()
  execute_process(COMMAND git status --porcelain --untracked-files=no WORKING_DIRECTORY ${SRC}
                  OUTPUT_VARIABLE dirty OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(dirty)
    string(APPEND rev "-dirty")
  endif()
endif()
set(content "// Generated at build time by cmake/revision.cmake; do not edit.\n#include \"talus/core/revision.hpp\"\n\nconst char* talus::git_revision() { return \"${rev}\"; }\n")
set(old "")
if(EXISTS ${OUT})
  file(READ ${OUT} old)
endif()
if(NOT old STREQUAL content)
  file(WRITE ${OUT} "${content}")
endif()
