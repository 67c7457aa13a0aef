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
  // Flip a payload byte: the whole-file checksum must catch it, and in a version 1 file (no
  // trailer) the entry's own checksum.
  auto flipped = bytes;
  flipped[flipped.size() - 18] ^= 1;
  WriteFileAtomic(path, flipped);
  try {
    ArchiveReader::Load(path);
    FAIL() << "corruption not detected";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("fails its whole-file checksum"), std::string::npos);
  }
  std::vector<uint8_t> v1(flipped.begin(), flipped.end() - 8);
  v1[8] = 1;
  try {
    ArchiveReader::Parse(v1, "v1");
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
// The whole-file checksum (version 2) covers what the entry checksums do not: a flipped bit in
// an entry's name loaded as an entry of another name. Version 1 files (no trailer) still read.
TEST(Archive, WholeFileChecksumCatchesADamagedNameAndVersionOneStillReads) {
  ArchiveWriter w;
  w.PutText("payload", "abc");
  const auto path = TempPath("name.ckpt");
  w.Save(path);
  auto bytes = ReadFile(path);
  ASSERT_EQ(bytes.size(), 8u + 4 + 8 + (8 + 7) + 8 + 8 + 3 + 8);
  EXPECT_EQ(bytes[8], 2);  // version
  auto renamed = bytes;
  renamed[8 + 4 + 8 + 8] ^= 0x20;  // "payload" -> "Payload"
  WriteFileAtomic(path, renamed);
  try {
    ArchiveReader::Load(path);
    FAIL() << "a damaged name was not detected";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("fails its whole-file checksum"), std::string::npos)
        << e.what();
  }
  // The same file as version 1 wrote it: no trailer, version 1; the entry checksums still hold.
  std::vector<uint8_t> v1(bytes.begin(), bytes.end() - 8);
  v1[8] = 1;
  EXPECT_EQ(ArchiveReader::Parse(v1, "v1").GetText("payload"), "abc");
}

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
