// Fuzz target: seer's offline label files (data/labels; docs/formats.md), read alone (the
// format) and against the dataset they name (checksum, transitions, every pair's segments).
// SEER_FUZZ_WRITE_SEEDS=DIR writes the seed corpus (label files of the fixture dataset) and exits.
#include <cstdlib>
#include <fstream>

#include "fuzz/dataset_fixture.h"
#include "fuzz/fuzz_util.h"
#include "seer/data/labels.h"

namespace {

void WriteSeeds(const std::string& dir) {
  using namespace seer::data;
  const auto& f = seer::fuzz::GetDatasetFixture();
  int n = 0;
  for (const char* teacher : {"oracle", "mistake", "equal"}) {
    ScriptedLabelOptions o;
    o.pairs = 6;
    o.teacher = teacher;
    o.seed = 3;
    o.segment = 10;
    const OfflineLabels l = MakeScriptedLabels(f.dataset, f.view, "small.hdf5", o);
    std::ofstream(dir + "/labels_" + std::to_string(n++)) << FormatLabels(l);
  }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  if (const char* dir = std::getenv("SEER_FUZZ_WRITE_SEEDS")) {
    WriteSeeds(dir);
    std::exit(0);
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace seer;
  const auto& f = seer::fuzz::GetDatasetFixture();
  fuzz::TempFile file({data, size}, ".labels");
  fuzz::Clean([&] {
    const data::OfflineLabels l = data::ParseLabels(file.path());
    (void)data::FormatLabels(l);
    (void)data::LastPairs(l, 3);
  });
  fuzz::Clean([&] { (void)data::ReadLabels(file.path(), f.dataset, f.view); });
  return 0;
}
