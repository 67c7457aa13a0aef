// Fuzz target: the D4RL-layout HDF5 reader (data/d4rl) and what reads its result: Validate, the
// qlearning view, trajectory splitting, `seer dataset info`. The bytes are an HDF5 file; libhdf5
// itself is Debian's build (not instrumented), so only seer's side of it gets coverage feedback.
// SEER_FUZZ_WRITE_SEEDS=DIR writes the seed corpus (the fixture dataset as float32 and float64,
// compressed and not) and exits.
#include <cstdlib>

#include "fuzz/dataset_fixture.h"
#include "fuzz/fuzz_util.h"
#include "seer/data/d4rl.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  using namespace seer::data;
  if (const char* dir = std::getenv("SEER_FUZZ_WRITE_SEEDS")) {
    D4rlDataset d = seer::fuzz::SmallDataset();
    WriteD4rl(std::string(dir) + "/f32_gzip.hdf5", d, {.gzip_level = 4, .chunk_rows = 100});
    d.float_type = FloatType::kFloat64;
    WriteD4rl(std::string(dir) + "/f64_plain.hdf5", d, {.gzip_level = 0});
    d.float_type = FloatType::kFloat32;
    d.qpos.clear();
    d.nq = 0;
    d.metadata.clear();
    d.rows = 50;
    d.observations.resize(150);
    d.actions.resize(100);
    d.rewards.resize(50);
    d.terminals.resize(50);
    d.timeouts.resize(50);
    WriteD4rl(std::string(dir) + "/minimal.hdf5", d, {.gzip_level = 0});
    std::exit(0);
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace seer;
  fuzz::TempFile file({data, size}, ".hdf5");
  fuzz::Clean([&] {
    const data::D4rlDataset d = data::ReadD4rl(file.path());
    data::Validate(d, file.path());
    const data::TransitionStore view = data::QLearningView(d);
    (void)data::SplitTrajectories(d);
    (void)view.size;
  });
  fuzz::Clean([&] { (void)data::DatasetInfo(file.path()); });
  return 0;
}
