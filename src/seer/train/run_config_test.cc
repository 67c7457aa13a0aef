// Tests for train/run_config: composition order and errors naming the key.
#include "seer/train/run_config.h"

#include <gtest/gtest.h>

#include <cstdlib>

#include "seer/core/error.h"

namespace seer {
namespace {

std::string ConfigDir() { return std::string(std::getenv("SEER_SOURCE_DIR")) + "/configs"; }

TEST(RunConfig, DefaultsAndOverrides) {
  const RunConfig c = ComposeRunConfig(ConfigDir(), {"seed=7", "train.steps=500"});
  EXPECT_EQ(c.task, "sokoban-push-5x5-1");
  EXPECT_EQ(c.method, "random");
  EXPECT_EQ(c.seed, 7);
  EXPECT_EQ(c.train.steps, 500);
  EXPECT_EQ(c.agent.kind, "random");
}

TEST(RunConfig, UnknownTaskAndMethod) {
  try {
    ComposeRunConfig(ConfigDir(), {"task=sokoban-push-5x5-3"});
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("config key 'task' (command line): "
                                         "'sokoban-push-5x5-3' is not one of:"),
              std::string::npos)
        << e.what();
  }
  try {
    ComposeRunConfig(ConfigDir(), {"method=randm"});
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no preset 'randm'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("did you mean 'random'?"), std::string::npos);
  }
}

TEST(RunConfig, ResolvedYamlLoadsBack) {
  std::string yaml;
  const RunConfig c = ComposeRunConfig(ConfigDir(), {"seed=3", "threads=2"}, &yaml);
  const std::string path = "/tmp/seer_run_config_test.yaml";
  {
    std::FILE* f = std::fopen(path.c_str(), "w");
    std::fputs(yaml.c_str(), f);
    std::fclose(f);
  }
  const RunConfig d = LoadResolvedConfig(path);
  EXPECT_EQ(d.seed, 3);
  EXPECT_EQ(d.threads, 2);
  EXPECT_EQ(d.task, c.task);
}

}  // namespace
}  // namespace seer
