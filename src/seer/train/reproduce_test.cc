// Committed experiment runs reproduced by today's code, bit for bit, on their own BLAS kernel:
// each run's own config.yaml (train.steps kept, so every schedule is the run's), stopped at a
// step; every column the committed eval.csv has must equal today's at each evaluation up to it.
// The committed runs used OpenBLAS's Haswell kernel (their log.txt); ctest sets
// OPENBLAS_CORETYPE=Haswell so that the GEMMs match on any AVX2 machine, and
// ONEDNN_MAX_CPU_ISA=AVX2 so that the Sokoban network's convolution does too: on an AVX-512 CPU
// (session 15's AMD EPYC) oneDNN's own kernels give other last bits, and these runs diverge by
// step 10,000 (docs/architecture.md, "Reproducibility"). Each TEST here is registered with ctest
// by name in CMakeLists.txt, which sets those variables: add a new one there too. A failure means today's code computes other numbers than the commit that
// made the run: say why in the commit that changes them, and rerun what compares against it.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <functional>
#include <string>

#include "seer/core/csv.h"
#include "seer/core/fs.h"
#include "seer/core/run_dir.h"
#include "seer/train/run_config.h"
#include "seer/train/trainer.h"

namespace fs = std::filesystem;

namespace seer {
namespace {

void ExpectReproduces(const std::string& run, int64_t stop) {
  const fs::path committed = fs::path(std::getenv("SEER_SOURCE_DIR")) / run;
  RunConfig c = LoadResolvedConfig((committed / "config.yaml").string());
  // One folder per replayed run: ctest runs the tests side by side.
  const fs::path root = fs::temp_directory_path() /
                        ("seer_reproduce_test_" + std::to_string(std::hash<std::string>{}(run)));
  fs::remove_all(root);
  c.runs_dir = root.string();
  c.name = "seed1";
  c.train.progress_seconds = 86400;
  std::string yaml = ReadTextFile((committed / "config.yaml").string());
  {
    Trainer t(c, RunDir::Create(c.runs_dir, c.task, c.method, c.name), yaml);
    t.set_stop_at_step(stop);
    ASSERT_EQ(t.Run(), Trainer::Outcome::kInterrupted);
  }
  const CsvTable want = ReadCsv((committed / "eval.csv").string());
  const CsvTable got = ReadCsv((root / c.task / c.method / c.name / "eval.csv").string());
  size_t n = 0;
  while (n < want.rows.size() && want.rows[n][0] <= stop) ++n;
  ASSERT_GE(n, 1u);
  ASSERT_GE(got.rows.size(), n);
  for (size_t r = 0; r < n; ++r) {
    for (size_t k = 0; k < want.columns.size(); ++k) {
      const int g = got.Column(want.columns[k]);
      ASSERT_GE(g, 0) << want.columns[k];
      EXPECT_EQ(got.rows[r][g], want.rows[r][k]) << want.columns[k] << " at step "
                                                 << want.rows[r][0];
    }
  }
}

// The README's main job as it was until session 14 (10 held-out rooms), rerun at commit 1d170a2
// (results/main-job/runs-1d170a2): SEER on Push-5x5-1, seed 1, to 30k steps: three evaluations,
// ten feedback sessions with their reward training, relabelling and graph sweeps, and the
// KL-regularised DQN updates.
TEST(Reproduce, MainJobSeerRunToThirtyThousandSteps) {
  ExpectReproduces("results/main-job/runs-1d170a2/sokoban-push-5x5-1/seer/seed1", 30000);
}

// The README's main job today (50 held-out rooms; results/main-job/runs-eval50), seed 1, to 30k.
TEST(Reproduce, MainJobWithFiftyRoomsToThirtyThousandSteps) {
  ExpectReproduces("results/main-job/runs-eval50/sokoban-push-5x5-1/seer/seed1", 30000);
}

// PEBBLE on cheetah run (100 labels, a session every 8000 steps), seed 1, made by the program
// pinned at ad4105e (results/learning-unchanged's cheetah part, which is also results/baselines'
// program and protocol), to 20k steps: SAC's updates with the vector-output critics and the fused
// tanh-Gaussian sample, the unsupervised phase, the first feedback session with its reward
// training, relabelling and critic reset, and 10k steps on r̂. Issue 21: a committed pebble run
// that today's code reproduces bit for bit.
TEST(Reproduce, PebbleCheetahToTwentyThousandSteps) {
  ExpectReproduces("results/learning-unchanged/runs/dmc-cheetah-run/pebble/seed1", 20000);
}

}  // namespace
}  // namespace seer
