// The damaged-files campaign (issue 24, docs/reliability.md): truncated, bit-flipped and
// torn copies of seer's own files, each read by the reader seer uses for it. A clean outcome is
// a seer::Error whose message names the damaged file, or (when the damage missed every byte
// that matters, say in HDF5's free space) a read that returns exactly the original's content.
// Anything else is a failure: a read of other content, another exception, a message that does
// not name the file, or a file written beside it. A crash or sanitizer report ends the program
// (run the sanitized build: build-sanitize/damage_campaign).
//
//   damage_campaign OUT_DIR COUNT SEED [ARCHIVE...]
//
// Damages COUNT copies of each original: an HDF5 dataset seer wrote (uncompressed and gzip),
// an offline label file, and every ARCHIVE given (checkpoints, preference datasets). Prints a
// table row per original; exits 1 on any failure, keeping the failing copies in OUT_DIR.
#include <filesystem>
#include <functional>
#include <iostream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "fuzz/dataset_fixture.h"
#include "seer/core/archive.h"
#include "seer/core/error.h"
#include "seer/core/fs.h"
#include "seer/core/rng.h"
#include "seer/data/d4rl.h"
#include "seer/data/labels.h"

namespace seer {
namespace {

namespace fs = std::filesystem;

enum class Damage { kTruncate, kFlipBits, kTornBlock };
const char* DamageName(Damage d) {
  switch (d) {
    case Damage::kTruncate: return "truncated";
    case Damage::kFlipBits: return "bit-flipped";
    case Damage::kTornBlock: return "torn block";
  }
  return "?";
}

// One damaged copy: cut at a uniform length, 1 to 8 flipped bits at uniform places, or a
// 512-byte block (at a multiple of 512) replaced by zeros or by random bytes, as a torn write.
std::vector<uint8_t> Damaged(const std::vector<uint8_t>& original, Damage kind, Rng& rng) {
  std::vector<uint8_t> d = original;
  switch (kind) {
    case Damage::kTruncate:
      d.resize(rng.Below(original.size()));
      break;
    case Damage::kFlipBits: {
      const int flips = static_cast<int>(rng.IntInclusive(1, 8));
      for (int i = 0; i < flips; ++i) d[rng.Below(d.size())] ^= uint8_t(1u << rng.Below(8));
      break;
    }
    case Damage::kTornBlock: {
      const size_t blocks = (d.size() + 511) / 512;
      const size_t begin = 512 * rng.Below(blocks);
      const bool zeros = rng.Bernoulli(0.5);
      for (size_t i = begin; i < std::min(d.size(), begin + 512); ++i) {
        d[i] = zeros ? 0 : static_cast<uint8_t>(rng.Below(256));
      }
      break;
    }
  }
  return d;
}

// The names of the files in `dir`, to see that a read wrote nothing.
std::set<std::string> Listing(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
  return names;
}

// A reader returns a fingerprint of what it read (equal fingerprints: equal content).
using Reader = std::function<std::string(const std::string& path)>;

struct Tally {
  int tried = 0, rejected = 0, identical = 0, failed = 0;
  int by_kind[3] = {0, 0, 0};
};

Tally Campaign(const std::string& label, const std::string& original_path, const Reader& read,
               const fs::path& out, int count, Rng rng) {
  const std::vector<uint8_t> original = ReadFile(original_path);
  const std::string expected = read(original_path);
  const fs::path dir = out / label;
  fs::create_directories(dir);
  const std::string ext = fs::path(original_path).extension().string();
  Tally t;
  for (int i = 0; i < count; ++i) {
    const auto kind = static_cast<Damage>(rng.Below(3));
    const std::vector<uint8_t> bytes = Damaged(original, kind, rng);
    if (bytes == original) continue;  // a torn block of the same bytes: not damage
    ++t.tried;
    ++t.by_kind[static_cast<int>(kind)];
    const std::string path = (dir / ("damaged_" + std::to_string(i) + ext)).string();
    WriteFileAtomic(path, bytes);
    const std::set<std::string> before = Listing(dir);
    std::string failure;
    try {
      const std::string got = read(path);
      if (got == expected) {
        ++t.identical;
      } else {
        failure = "read other content without an error";
      }
    } catch (const Error& e) {
      const std::string what = e.what();
      if (what.find(path) == std::string::npos) {
        failure = "the error does not name the file: " + what;
      } else {
        ++t.rejected;
      }
    } catch (const std::exception& e) {
      failure = std::string("not a seer::Error: ") + e.what();
    }
    if (failure.empty() && Listing(dir) != before) failure = "the read wrote a file";
    if (!failure.empty()) {
      ++t.failed;
      std::cout << "FAIL " << label << " " << path << " (" << DamageName(kind) << "): " << failure
                << "\n";
    } else {
      fs::remove(path);
    }
  }
  std::cout << "| " << label << " | " << original.size() << " | " << t.tried << " ("
            << t.by_kind[0] << " truncated, " << t.by_kind[1] << " bit-flipped, " << t.by_kind[2]
            << " torn) | " << t.rejected << " | " << t.identical << " | " << t.failed << " |"
            << std::endl;
  return t;
}

std::string ArchiveFingerprint(const std::string& path) {
  const ArchiveReader a = ArchiveReader::Load(path);
  std::ostringstream o;
  for (const std::string& name : a.Names()) {
    const auto& data = a.Get(name);
    o << name << ":" << data.size() << ":" << std::string(data.begin(), data.end()) << ";";
  }
  return o.str();
}

int Run(int argc, char** argv) {
  if (argc < 4) {
    std::cerr << "usage: damage_campaign OUT_DIR COUNT SEED [ARCHIVE...]\n";
    return 2;
  }
  const fs::path out = argv[1];
  const int count = std::stoi(argv[2]);
  const Rng rng(std::stoull(argv[3]));
  fs::create_directories(out / "originals");

  // The originals made here: the fuzz targets' dataset, as seer writes it, and its labels.
  const auto& f = fuzz::GetDatasetFixture();
  const std::string plain = (out / "originals" / "dataset_plain.hdf5").string();
  const std::string gzip = (out / "originals" / "dataset_gzip.hdf5").string();
  data::WriteD4rl(plain, f.dataset, {.gzip_level = 0});
  data::WriteD4rl(gzip, f.dataset, {.gzip_level = 4, .chunk_rows = 100});
  data::ScriptedLabelOptions o;
  o.pairs = 40;
  o.segment = 10;
  o.teacher = "mistake";
  const std::string labels = (out / "originals" / "labels.txt").string();
  data::WriteLabels(labels, data::MakeScriptedLabels(f.dataset, f.view, "small.hdf5", o));

  const Reader hdf5 = [](const std::string& p) {
    return data::ContentChecksum(data::ReadD4rl(p));
  };
  const Reader label_file = [&](const std::string& p) {
    const data::OfflineLabels l = data::ReadLabels(p, f.dataset, f.view);
    std::ostringstream s;
    s << l.dataset << "|" << l.dataset_checksum << "|" << l.transitions << "|" << l.segment << "|"
      << l.source << "|" << l.teacher << "|" << l.ties << "|" << l.seed << "|" << l.margin << "|"
      << l.thres_skip << "|" << l.thres_equal << "|" << l.stats.asked << "|" << l.stats.skipped;
    for (const auto& p : l.pairs) {
      s << ";" << p.start_1 << "," << p.start_2 << "," << static_cast<int>(p.label);
    }
    return s.str();
  };

  std::cout << "| file | bytes | damaged copies | rejected with an error naming the file | read "
               "back identical | failures |\n|---|---|---|---|---|---|\n";
  std::vector<Tally> tallies;
  tallies.push_back(Campaign("hdf5_plain", plain, hdf5, out, count, rng.Derive("plain")));
  tallies.push_back(Campaign("hdf5_gzip", gzip, hdf5, out, count, rng.Derive("gzip")));
  tallies.push_back(Campaign("labels", labels, label_file, out, count, rng.Derive("labels")));
  for (int i = 4; i < argc; ++i) {
    const std::string name = "archive_" + fs::path(argv[i]).filename().string();
    tallies.push_back(Campaign(name, argv[i], ArchiveFingerprint, out, count, rng.Derive(name)));
  }
  Tally total;
  for (const Tally& t : tallies) {
    total.tried += t.tried;
    total.rejected += t.rejected;
    total.identical += t.identical;
    total.failed += t.failed;
  }
  std::cout << "| **total** | | " << total.tried << " | " << total.rejected << " | "
            << total.identical << " | " << total.failed << " |" << std::endl;
  return total.failed == 0 ? 0 : 1;
}

}  // namespace
}  // namespace seer

int main(int argc, char** argv) {
  try {
    return seer::Run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "damage_campaign: " << e.what() << "\n";
    return 2;
  }
}
