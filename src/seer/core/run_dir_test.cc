// Tests for core/run_dir: one writer per run directory, and the clean-up of killed writes.
#include "seer/core/run_dir.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "seer/core/error.h"

namespace seer {
namespace {

namespace fs = std::filesystem;

fs::path Root(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("seer_run_dir_test_" + name);
  fs::remove_all(p);
  return p;
}

// A new run with the files Open looks for.
RunDir MakeRun(const fs::path& root) {
  RunDir a = RunDir::Create(root.string(), "task", "method", "run");
  for (const char* f : {"config.yaml", "train.csv", "eval.csv"}) std::ofstream(a.File(f)) << "x\n";
  return a;
}

// A second process (or object) on a run being written gets an error naming the run; the lock
// goes with the first object. Inspect reads while the run is locked.
TEST(RunDir, OneWriterAtATime) {
  const fs::path root = Root("lock");
  std::string path;
  {
    RunDir a = MakeRun(root);
    path = a.path();
    try {
      RunDir b = RunDir::Open(path);
      FAIL() << "opened a run that another RunDir writes";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("in use by another seer process"), std::string::npos)
          << e.what();
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
    }
    EXPECT_EQ(RunDir::Inspect(path).path(), path);
  }
  EXPECT_NO_THROW(RunDir::Open(path));
  fs::remove_all(root);
}

// A checkpoint write cut by kill -9 leaves its temp file; resuming removes it, and only it.
TEST(RunDir, OpenRemovesTempFilesOfKilledWrites) {
  const fs::path root = Root("tmp");
  std::string path;
  {
    RunDir a = MakeRun(root);
    path = a.path();
    std::ofstream(a.checkpoint_dir() + "/step_100.ckpt") << "c";
    std::ofstream(a.checkpoint_dir() + "/step_200.ckpt.tmp") << "half";
  }
  RunDir b = RunDir::Open(path);
  EXPECT_TRUE(fs::exists(b.checkpoint_dir() + "/step_100.ckpt"));
  EXPECT_FALSE(fs::exists(b.checkpoint_dir() + "/step_200.ckpt.tmp"));
  fs::remove_all(root);
}

}  // namespace
}  // namespace seer
