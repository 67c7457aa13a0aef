// Fuzz target: the checkpoint archive and the torch-free decoders of its entries.
// Input: the first byte chooses what the rest is. 0: a whole archive file (magic, version,
// entries, checksums; the same parser reads preference-dataset files). Otherwise the rest is one
// entry's data, as if an archive's checksum had matched: 1 the episode store, 2 the preference
// dataset, 3 a label-store segment record, 4–6 an environment state (Sokoban, CraftEnv, a
// MuJoCo task), 7 SEER's graph memory (Q̂ of the discrete tasks). Only the decoders written here are fuzzed: torch's own module loader is not.
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <memory>

#include "fuzz/fuzz_util.h"
#include "seer/core/archive.h"
#include "seer/envs/registry.h"
#include "seer/human/human_teacher.h"
#include "seer/pref/dataset.h"
#include "seer/qhat/graph_memory.h"
#include "seer/replay/episode_store.h"

namespace {

struct Fixture {
  std::unique_ptr<seer::Env> sokoban = seer::MakeEnv("sokoban-push-5x5-1");
  std::unique_ptr<seer::Env> craft = seer::MakeEnv("craft-strip");
  std::unique_ptr<seer::Env> cheetah = seer::MakeEnv("dmc-cheetah-run");
};

Fixture& Get() {
  static Fixture f;
  return f;
}

void WriteSeed(const std::string& path, uint8_t mode, std::span<const uint8_t> bytes) {
  std::ofstream out(path, std::ios::binary);
  out.put(static_cast<char>(mode));
  out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
}

// An episode of random Sokoban steps, the store that holds it, a dataset of two of its pairs.
void WriteSeeds(const std::string& dir) {
  using namespace seer;
  Fixture& f = Get();
  const StepLayout layout = StepLayout::FromSpec(f.sokoban->spec());
  EpisodeStore store(layout, 20);
  for (int e = 0; e < 2; ++e) {
    TimeStep ts = f.sokoban->Reset(11 + e);
    store.BeginEpisode(11 + e, f.sokoban->State());
    for (int t = 0; t < 60 && !(ts.terminated || ts.truncated); ++t) {
      const Action a = Action::Discrete((t * 7 + e) % 8);
      const ObsView obs = ts.observation;
      ts = f.sokoban->Step(a);
      store.AddStep(obs, a, ts.reward);
    }
    store.EndEpisode();
  }
  const std::vector<uint8_t> episodes = store.Save();
  WriteSeed(dir + "/episodes", 1, episodes);
  PreferenceDataset d(layout, 50, 1000);
  d.Add({store.Extract(0, 0, 50), store.Extract(1, 1, 50)}, Label::kFirst);
  d.Add({store.Extract(1, 0, 50), store.Extract(0, 1, 50)}, Label::kEqual);
  const std::vector<uint8_t> dataset = d.Serialize();
  WriteSeed(dir + "/dataset", 2, dataset);
  const std::string tmp = dir + "/.archive.tmp";
  ArchiveWriter w;
  w.PutText("format", "seer preference dataset 1");
  w.Put("dataset", dataset);
  w.Save(tmp);
  {
    std::ifstream in(tmp, std::ios::binary);
    const std::vector<uint8_t> bytes{std::istreambuf_iterator<char>(in), {}};
    WriteSeed(dir + "/archive", 0, bytes);
  }
  std::remove(tmp.c_str());
  const std::vector<uint8_t> segment = EncodeSegment(store.Extract(0, 1, 20));
  WriteSeed(dir + "/segment", 3, segment);
  WriteSeed(dir + "/state_sokoban", 4, f.sokoban->State());
  f.craft->Reset(5);
  WriteSeed(dir + "/state_craft", 5, f.craft->State());
  f.cheetah->Reset(5);
  WriteSeed(dir + "/state_cheetah", 6, f.cheetah->State());
  GraphMemory g;
  const std::vector<uint8_t> a = {1, 2, 3}, b = {4, 5, 6}, c = {7, 8, 9};
  g.Insert(a, 0, 0.5f, b, false);
  g.Insert(b, 1, -0.25f, c, false);
  g.Insert(c, 2, 1.0f, a, true);
  Rng rng(2);
  g.EndEpisode(rng);
  g.Insert(a, 1, 0.1f, c, false);
  WriteSeed(dir + "/graph", 7, g.Save());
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
  if (size == 0) return 0;
  const std::span<const uint8_t> rest(data + 1, size - 1);
  Fixture& f = Get();
  switch (data[0] % 8) {
    case 0:
      fuzz::Clean([&] {
        const ArchiveReader a = ArchiveReader::Parse(rest, "fuzz.ckpt");
        if (a.Has("format")) (void)a.GetText("format");
        if (a.Has("dataset")) {
          PreferenceDataset d(StepLayout::FromSpec(f.sokoban->spec()), 50, 1000);
          d.Deserialize(a.Get("dataset"), "fuzz dataset");
        }
      });
      break;
    case 1:
      fuzz::Clean([&] {
        EpisodeStore s(StepLayout::FromSpec(f.sokoban->spec()), 20);
        s.Load(rest);
      });
      break;
    case 2:
      fuzz::Clean([&] {
        PreferenceDataset d(StepLayout::FromSpec(f.sokoban->spec()), 50, 1000);
        d.Deserialize(rest, "fuzz dataset");
      });
      break;
    case 3:
      fuzz::Clean([&] { (void)DecodeSegment(rest, "fuzz segment"); });
      break;
    case 4:
      fuzz::Clean([&] { (void)f.sokoban->Restore(EnvState(rest.begin(), rest.end())); });
      break;
    case 5:
      fuzz::Clean([&] { (void)f.craft->Restore(EnvState(rest.begin(), rest.end())); });
      break;
    case 6:
      fuzz::Clean([&] { (void)f.cheetah->Restore(EnvState(rest.begin(), rest.end())); });
      break;
    case 7:
      fuzz::Clean([&] {
        GraphMemory g;
        g.Load(rest);
        Rng rng(1);
        (void)g.EndEpisode(rng);
      });
      break;
  }
  return 0;
}
