// Checkpoint archive: named binary entries in one self-describing file.
//
// Format (docs/formats.md): magic "SEERARC1", u32 format version, u64 entry count, then per entry
// u64 name length, name bytes, u64 size, u64 XXH64 of the data, data. Files are written atomically
// (fs.h); Load verifies the magic, the version and every checksum and throws seer::Error naming
// the file and entry on any mismatch, so a torn or corrupt checkpoint is never half-restored.
// Torch-free: tensors and modules are stored as entries serialized by their owners.
#pragma once

#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <vector>

namespace seer {

class ArchiveWriter {
 public:
  void Put(const std::string& name, std::vector<uint8_t> data);
  void PutText(const std::string& name, const std::string& text);
  // Writes every entry to `path` atomically.
  void Save(const std::string& path) const;

 private:
  std::map<std::string, std::vector<uint8_t>> entries_;
};

class ArchiveReader {
 public:
  static ArchiveReader Load(const std::string& path);
  // The same checks on bytes already in memory; `path` names them in errors.
  static ArchiveReader Parse(std::span<const uint8_t> data, const std::string& path);
  bool Has(const std::string& name) const { return entries_.count(name) > 0; }
  // Every entry's name, sorted.
  std::vector<std::string> Names() const {
    std::vector<std::string> names;
    for (const auto& [name, data] : entries_) names.push_back(name);
    return names;
  }
  // The data of entry `name`; throws seer::Error naming the file when it is missing.
  const std::vector<uint8_t>& Get(const std::string& name) const;
  std::string GetText(const std::string& name) const;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::map<std::string, std::vector<uint8_t>> entries_;
};

}  // namespace seer
