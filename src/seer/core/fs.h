// File helpers: atomic writes (temp file, fsync, rename, fsync of the directory).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace seer {

// Writes `data` to `path` so that readers see either the old file or the whole new one.
// Throws seer::Error naming the path on failure; no partial file is left behind.
void WriteFileAtomic(const std::string& path, std::span<const uint8_t> data);
void WriteFileAtomic(const std::string& path, const std::string& text);

// Reads a whole file; throws seer::Error naming the path when it cannot.
std::vector<uint8_t> ReadFile(const std::string& path);
std::string ReadTextFile(const std::string& path);

// The stems of the *.yaml files directly in `dir`, sorted (empty when it is not a folder): the
// preset names of a configs/ folder.
std::vector<std::string> YamlStems(const std::string& dir);

}  // namespace seer
