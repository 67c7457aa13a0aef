// Fuzz target: Preference Transformer's human labels as seer imports them (data/labels
// ImportPtLabels): the text scripts/pt_labels.py makes from PT's pickles ("start_1 start_2
// label" lines, PT's 0 / 1 / −1), checked against the fixture dataset. The pickles themselves are
// read by Python's restricted unpickler (scripts/pt_labels.py), fuzzed by
// scripts/fuzz_pt_pickles.py. SEER_FUZZ_WRITE_SEEDS=DIR writes the seed corpus and exits.
#include <cstdlib>
#include <fstream>

#include "fuzz/dataset_fixture.h"
#include "fuzz/fuzz_util.h"
#include "seer/data/labels.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  if (const char* dir = std::getenv("SEER_FUZZ_WRITE_SEEDS")) {
    const auto starts = seer::data::ValidSegmentStarts(seer::fuzz::GetDatasetFixture().view, 10);
    {
      std::ofstream out(std::string(dir) + "/pt_0");
      out << "# source: fuzz seed\n";
      for (size_t i = 0; i + 1 < starts.size() && i < 12; i += 2) {
        out << starts[i] << " " << starts[starts.size() - 1 - i] << " " << int(i % 3) - 1
            << "\n";
      }
    }
    std::ofstream(std::string(dir) + "/pt_1") << "0 100 1\n40 200 0\n";
    std::exit(0);
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace seer;
  const auto& f = seer::fuzz::GetDatasetFixture();
  fuzz::TempFile file({data, size}, ".txt");
  for (const char* ties : {"equal", "first"}) {
    fuzz::Clean([&] {
      const data::OfflineLabels l =
          data::ImportPtLabels(file.path(), f.dataset, f.view, "small.hdf5", 10, ties);
      (void)data::FormatLabels(l);
    });
  }
  return 0;
}
