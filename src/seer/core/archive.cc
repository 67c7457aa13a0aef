#include "seer/core/archive.h"

#include <xxhash.h>

#include <cstring>

#include "seer/core/bytes.h"
#include "seer/core/error.h"
#include "seer/core/fs.h"

namespace seer {

namespace {
constexpr char kMagic[8] = {'S', 'E', 'E', 'R', 'A', 'R', 'C', '1'};
// Version 2 adds the trailer: XXH64 of every byte before it. The per-entry checksums of
// version 1 left the names, sizes and count unchecked (a flipped bit in a name loaded as an
// entry of another name); version 1 files are still read.
constexpr uint32_t kVersion = 2;
constexpr uint32_t kVersionWithoutTrailer = 1;
}  // namespace

void ArchiveWriter::Put(const std::string& name, std::vector<uint8_t> data) {
  entries_[name] = std::move(data);
}

void ArchiveWriter::PutText(const std::string& name, const std::string& text) {
  Put(name, std::vector<uint8_t>(text.begin(), text.end()));
}

void ArchiveWriter::Save(const std::string& path) const {
  ByteWriter w;
  for (char c : kMagic) w.Put(c);
  w.Put(kVersion);
  w.Put<uint64_t>(entries_.size());
  for (const auto& [name, data] : entries_) {
    w.PutString(name);
    w.Put<uint64_t>(data.size());
    w.Put<uint64_t>(XXH64(data.data(), data.size(), 0));
    w.bytes().insert(w.bytes().end(), data.begin(), data.end());
  }
  w.Put<uint64_t>(XXH64(w.bytes().data(), w.bytes().size(), 0));
  WriteFileAtomic(path, w.bytes());
}

ArchiveReader ArchiveReader::Load(const std::string& path) { return Parse(ReadFile(path), path); }

ArchiveReader ArchiveReader::Parse(std::span<const uint8_t> data, const std::string& path) {
  ArchiveReader a;
  a.path_ = path;
  ByteReader r(data, "checkpoint '" + path + "'");
  char magic[8];
  for (char& c : magic) c = r.Get<char>();
  if (std::memcmp(magic, kMagic, 8) != 0) {
    throw Error("'" + path + "' is not a seer checkpoint (bad magic)");
  }
  const auto version = r.Get<uint32_t>();
  if (version != kVersion && version != kVersionWithoutTrailer) {
    throw Error("checkpoint '" + path + "' has format version " + std::to_string(version) +
                ", this seer reads versions " + std::to_string(kVersionWithoutTrailer) + " and " +
                std::to_string(kVersion));
  }
  if (version == kVersion) {
    // The whole file first: any damage, also to a name or a size, is this one error.
    constexpr size_t kHead = 8 + 4 + 8, kTrailer = 8;
    uint64_t stored = 0;
    if (data.size() < kHead + kTrailer ||
        (std::memcpy(&stored, data.data() + data.size() - kTrailer, kTrailer),
         XXH64(data.data(), data.size() - kTrailer, 0) != stored)) {
      throw Error("checkpoint '" + path + "' fails its whole-file checksum (damaged or cut)");
    }
    data = data.first(data.size() - kTrailer);
    r = ByteReader(data, "checkpoint '" + path + "'");
    (void)r.GetSpan(8 + 4);  // the magic and version, read above
  }
  const auto n = r.Get<uint64_t>();
  for (uint64_t i = 0; i < n; ++i) {
    std::string name = r.GetString();
    if (a.entries_.count(name)) {
      throw Error("checkpoint '" + path + "': entry '" + name + "' appears twice");
    }
    const auto size = r.Get<uint64_t>();
    const auto hash = r.Get<uint64_t>();
    const auto span = r.GetSpan(size);
    std::vector<uint8_t> entry(span.begin(), span.end());
    if (XXH64(entry.data(), entry.size(), 0) != hash) {
      throw Error("checkpoint '" + path + "': entry '" + name + "' fails its checksum");
    }
    a.entries_[std::move(name)] = std::move(entry);
  }
  r.ExpectEnd();
  return a;
}

const std::vector<uint8_t>& ArchiveReader::Get(const std::string& name) const {
  auto it = entries_.find(name);
  if (it == entries_.end()) {
    throw Error("checkpoint '" + path_ + "' has no entry '" + name + "'");
  }
  return it->second;
}

std::string ArchiveReader::GetText(const std::string& name) const {
  const auto& d = Get(name);
  return std::string(d.begin(), d.end());
}

}  // namespace seer
