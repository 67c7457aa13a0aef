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
  EXPECT_EQ(c.method, "seer");
  EXPECT_EQ(c.seed, 7);
  EXPECT_EQ(c.train.steps, 500);
  // The seer preset: DQN, preferences with λ = 0.05, the graph and η = 6; the task preset's budget.
  EXPECT_EQ(c.agent.kind, "dqn");
  EXPECT_TRUE(c.pref.enabled);
  EXPECT_DOUBLE_EQ(c.pref.label_smoothing, 0.05);
  EXPECT_TRUE(c.seer.graph);
  EXPECT_DOUBLE_EQ(c.seer.eta, 6.0);
  EXPECT_EQ(c.pref.budget, 300);
  const RunConfig d = ComposeRunConfig(ConfigDir(), {"task=sokoban-push-7x7-2", "method=pebble"});
  EXPECT_EQ(d.agent.kind, "sac_discrete");
  EXPECT_EQ(d.pref.budget, 1000);
  EXPECT_DOUBLE_EQ(d.pref.label_smoothing, 0.0);
  EXPECT_FALSE(d.seer.graph);
}

// decisions.md item 1 (revised): continuous SEER presets default to η = 0.1, `seer-eta6` keeps
// the paper's printed 6, and the discrete presets keep η = 6 for this wave.
TEST(RunConfig, EtaDefaultsPerActionSpace) {
  for (const char* m : {"seer", "seer-no-smoothing", "seer-td3", "seer-alpha-kl"}) {
    const RunConfig c =
        ComposeRunConfig(ConfigDir(), {"task=dmc-cheetah-run", std::string("method=") + m});
    EXPECT_DOUBLE_EQ(c.seer.eta, 0.1) << m;
    EXPECT_TRUE(c.seer.q_xi) << m;
  }
  const RunConfig eta6 =
      ComposeRunConfig(ConfigDir(), {"task=dmc-walker-walk", "method=seer-eta6"});
  EXPECT_DOUBLE_EQ(eta6.seer.eta, 6.0);
  EXPECT_DOUBLE_EQ(eta6.pref.label_smoothing, 0.05);
  EXPECT_DOUBLE_EQ(
      ComposeRunConfig(ConfigDir(), {"task=dmc-cheetah-run", "method=seer-no-reg"}).seer.eta, 0.0);
  for (const char* m : {"seer", "seer-no-smoothing", "seer-sac"}) {
    EXPECT_DOUBLE_EQ(
        ComposeRunConfig(ConfigDir(), {"task=sokoban-push-7x7-2", std::string("method=") + m})
            .seer.eta,
        6.0)
        << m;
  }
}

// SURF and MRN presets: PEBBLE's settings plus their own sections (docs/algorithms/surf.md, mrn.md).
TEST(RunConfig, SurfAndMrnPresets) {
  const RunConfig pebble = ComposeRunConfig(ConfigDir(), {"task=dmc-cheetah-run", "method=pebble"});
  EXPECT_FALSE(pebble.surf.enabled);
  EXPECT_FALSE(pebble.mrn.enabled);
  const RunConfig surf = ComposeRunConfig(ConfigDir(), {"task=dmc-cheetah-run", "method=surf"});
  EXPECT_EQ(surf.agent.kind, "sac");
  EXPECT_EQ(surf.train.unsup_steps, pebble.train.unsup_steps);
  EXPECT_EQ(surf.pref.reward_epochs, pebble.pref.reward_epochs);
  EXPECT_TRUE(surf.surf.enabled);
  EXPECT_DOUBLE_EQ(surf.surf.threshold, 0.99);
  EXPECT_DOUBLE_EQ(surf.surf.lambda_u, 1.0);
  EXPECT_EQ(surf.surf.mu, 4);
  EXPECT_EQ(surf.surf.inv_label_ratio, 100);
  EXPECT_EQ(surf.surf.window, 5);
  EXPECT_EQ(surf.surf.crop, 5);
  const RunConfig mrn = ComposeRunConfig(ConfigDir(), {"task=dmc-walker-walk", "method=mrn"});
  EXPECT_EQ(mrn.agent.kind, "sac");
  EXPECT_TRUE(mrn.mrn.enabled);
  EXPECT_EQ(mrn.mrn.meta_steps, 1000);
  EXPECT_DOUBLE_EQ(mrn.mrn.outer_weight, 0.1);
  // Discrete: SURF and MRN on SAC-discrete (PEBBLE's discrete backbone).
  const RunConfig dsurf =
      ComposeRunConfig(ConfigDir(), {"task=sokoban-push-7x7-2", "method=surf"});
  EXPECT_EQ(dsurf.agent.kind, "sac_discrete");
  EXPECT_TRUE(dsurf.surf.enabled);
  EXPECT_EQ(dsurf.surf.inv_label_ratio, 10);
  const RunConfig dmrn = ComposeRunConfig(ConfigDir(), {"task=sokoban-push-7x7-2", "method=mrn"});
  EXPECT_EQ(dmrn.agent.kind, "sac_discrete");
  EXPECT_DOUBLE_EQ(dmrn.agent.target_entropy_scale, 0.5);
  EXPECT_TRUE(dmrn.mrn.enabled);
  EXPECT_EQ(dmrn.mrn.meta_steps, 1000);
  EXPECT_DOUBLE_EQ(dmrn.mrn.outer_weight, 0.1);
  EXPECT_EQ(dmrn.pref.budget, 1000);  // the task's budget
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
