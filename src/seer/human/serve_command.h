// `seer label serve RUN_DIR`: opens the run's label store and serves the label page until
// SIGINT / SIGTERM (docs/human.md).
#pragma once

#include <string>
#include <vector>

#include "seer/human/server.h"

namespace seer {

// The store every process of a run shares: RUN_DIR/labels.sqlite.
std::string LabelStorePath(const std::string& run_dir);

// Serves `run_dir`'s store with `options` (store_path and access_log are filled in when empty).
// Prints the login URL once on stdout; returns the exit code.
int LabelServeCommand(const std::string& run_dir, LabelServerOptions options);

}  // namespace seer
