// Tests for core/archive and the atomic file helpers.
#include "seer/core/archive.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "seer/core/bytes.h"
#include "seer/core/error.h"
#include "seer/core/fs.h"

namespace seer {
namespace {

std::string TempPath(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / "seer_archive_test";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

TEST(Archive, RoundTrip) {
  ArchiveWriter w;
  w.Put("a", {1, 2, 3});
  w.PutText("b", "hello");
  w.Put("empty", {});
  const auto path = TempPath("rt.ckpt");
  w.Save(path);
  const auto r = ArchiveReader::Load(path);
  EXPECT_EQ(r.Get("a"), (std::vector<uint8_t>{1, 2, 3}));
  EXPECT_EQ(r.GetText("b"), "hello");
  EXPECT_TRUE(r.Get("empty").empty());
  EXPECT_FALSE(r.Has("c"));
  EXPECT_THROW(r.Get("c"), Error);
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
}

TEST(Archive, DetectsCorruptionAndTruncation) {
  ArchiveWriter w;
  w.PutText("payload", std::string(1000, 'x'));
  const auto path = TempPath("bad.ckpt");
  w.Save(path);
  auto bytes = ReadFile(path);
  // Flip a payload byte: the checksum must catch it.
  auto flipped = bytes;
  flipped[flipped.size() - 10] ^= 1;
  WriteFileAtomic(path, flipped);
  try {
    ArchiveReader::Load(path);
    FAIL() << "corruption not detected";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("entry 'payload' fails its checksum"), std::string::npos);
  }
  // Truncate: the reader must refuse it.
  bytes.resize(bytes.size() / 2);
  WriteFileAtomic(path, bytes);
  EXPECT_THROW(ArchiveReader::Load(path), Error);
  // Not an archive at all.
  WriteFileAtomic(path, std::string("hello world, not a checkpoint"));
  EXPECT_THROW(ArchiveReader::Load(path), Error);
  EXPECT_THROW(ArchiveReader::Load(TempPath("missing.ckpt")), Error);
}

}  // namespace
}  // namespace seer

namespace seer {
namespace {

// Parse reads bytes in memory with Load's checks (the checkpoint fuzz target's entry).
TEST(Archive, ParseFromMemory) {
  ArchiveWriter w;
  w.PutText("format", "test 1");
  const std::string path = TempPath("parse.ckpt");
  w.Save(path);
  const std::vector<uint8_t> bytes = ReadFile(path);
  EXPECT_EQ(ArchiveReader::Parse(bytes, "mem").GetText("format"), "test 1");
  std::vector<uint8_t> cut(bytes.begin(), bytes.end() - 1);
  EXPECT_THROW(ArchiveReader::Parse(cut, "mem"), Error);
  EXPECT_THROW(ArchiveReader::Parse({}, "mem"), Error);
}

// Found by fuzzing: a byte other than 0 or 1 read as a bool, and an empty vector (memcpy from
// a null pointer), are clean errors or values, not undefined behaviour.
TEST(ByteReader, BoolsAndEmptyVectors) {
  ByteWriter w;
  w.Put<uint8_t>(1);
  w.Put<uint8_t>(2);
  w.PutVector(std::vector<double>{});
  const std::vector<uint8_t> data = w.Take();
  ByteReader r(data, "test");
  EXPECT_TRUE(r.Get<bool>());
  EXPECT_THROW(r.Get<bool>(), Error);
  ByteReader e(std::span<const uint8_t>(data).subspan(2), "test");
  EXPECT_TRUE(e.GetVector<double>().empty());
  EXPECT_TRUE(e.AtEnd());
}

}  // namespace
}  // namespace seer
