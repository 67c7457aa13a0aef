// Which source the running program was built from: the git commit and whether the tracked files
// differed from it (a "dirty" tree). Generated at every build (cmake/source_info.cmake), linked
// into the `seer` program only; every run records it in log.txt and config.yaml.
#pragma once

#include <string>

namespace seer {

const char* SourceCommit();  // 40 hex digits, or "unknown" (no git and no SEER_SOURCE_COMMIT)
bool SourceDirty();
// "commit <sha>" plus " (dirty tree)" where it applies.
inline std::string SourceDescription() {
  return std::string("commit ") + SourceCommit() + (SourceDirty() ? " (dirty tree)" : "");
}

}  // namespace seer
