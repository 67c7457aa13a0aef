# Run at build time (cmake -P): writes OUT, a C++ file with the git commit of SRC and whether its
# tracked files differ from it, rewriting OUT only when that changes (so that only the `seer`
# program relinks). A tree without git (an exported archive) uses COMMIT_FALLBACK, given at
# configure time as -DSEER_SOURCE_COMMIT=<sha>, or "unknown".
set(commit "")
set(dirty "false")
find_program(GIT git)
if(GIT AND EXISTS "${SRC}/.git")
  execute_process(COMMAND "${GIT}" -C "${SRC}" rev-parse HEAD
                  OUTPUT_VARIABLE commit OUTPUT_STRIP_TRAILING_WHITESPACE
                  RESULT_VARIABLE rc ERROR_QUIET)
  if(NOT rc EQUAL 0)
    set(commit "")
  else()
    execute_process(COMMAND "${GIT}" -C "${SRC}" status --porcelain --untracked-files=no
                    OUTPUT_VARIABLE changes OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    if(NOT changes STREQUAL "")
      set(dirty "true")
    endif()
  endif()
endif()
if(commit STREQUAL "")
  if(COMMIT_FALLBACK)
    set(commit "${COMMIT_FALLBACK}")
  else()
    set(commit "unknown")
  endif()
endif()
set(text "// Generated at build time by cmake/source_info.cmake.\n#include \"seer/core/source_info.h\"\nnamespace seer {\nconst char* SourceCommit() { return \"${commit}\"; }\nbool SourceDirty() { return ${dirty}; }\n}  // namespace seer\n")
if(EXISTS "${OUT}")
  file(READ "${OUT}" old)
else()
  set(old "")
endif()
if(NOT old STREQUAL text)
  file(WRITE "${OUT}" "${text}")
endif()
