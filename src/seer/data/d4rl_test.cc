// Tests of the D4RL layer on the fixtures of testdata/ (written by testdata/make_fixtures.py with
// h5py). The fixture's 12 rows: observations[i, j] = i + j/100, next_observations[i, j] =
// i + 0.5 + j/100, actions[i, k] = (k+1)/10 - i/100, rewards[i] = i/2, a timeout at row 4 and a
// terminal at row 7.
#include "seer/data/d4rl.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <memory>
#include <ostream>
#include <string>
#include <thread>
#include <vector>

#include "seer/core/error.h"
#include "seer/core/fs.h"

namespace seer::data {
namespace {

std::string Fixture(const std::string& name) {
  const char* root = std::getenv("SEER_SOURCE_DIR");
  return std::string(root != nullptr ? root : ".") + "/src/seer/data/testdata/" + name;
}

std::string TempPath(const std::string& name) {
  return (std::filesystem::path(::testing::TempDir()) / name).string();
}

// Output of a shell command (h5ls), or the failure.
std::string Shell(const std::string& command) {
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), pclose);
  if (!pipe) return "popen failed";
  std::string out;
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), pipe.get())) > 0) out.append(buf.data(), n);
  return out;
}

// The "keys:" block of DatasetInfo (names, shapes, dtypes), without the file line.
std::string KeysBlock(const std::string& path) {
  const std::string info = DatasetInfo(path);
  const size_t begin = info.find("keys:\n");
  const size_t end = info.find("rows:");
  return info.substr(begin, end - begin);
}

void ExpectFixtureValues(const D4rlDataset& d) {
  ASSERT_EQ(d.rows, 12);
  ASSERT_EQ(d.obs_dim, 11);
  ASSERT_EQ(d.act_dim, 3);
  for (int i = 0; i < 12; ++i) {
    for (int j = 0; j < 11; ++j) {
      EXPECT_EQ(d.observations[i * 11 + j], static_cast<float>(i + j / 100.0));
      EXPECT_EQ(d.next_observations[i * 11 + j], static_cast<float>(i + 0.5 + j / 100.0));
    }
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(d.actions[i * 3 + k], static_cast<float>((k + 1) / 10.0 - i / 100.0));
    }
    EXPECT_EQ(d.rewards[i], i / 2.0f);
    EXPECT_EQ(d.terminals[i], i == 7 ? 1 : 0) << i;
    EXPECT_EQ(d.timeouts[i], i == 4 ? 1 : 0) << i;
    EXPECT_EQ(d.action_log_probs[i], -i / 4.0f);
  }
  ASSERT_EQ(d.nq, 6);
  ASSERT_EQ(d.nv, 6);
  EXPECT_EQ(d.qpos[5 * 6 + 2], 52.0f);
  EXPECT_EQ(d.qvel[3 * 6 + 4], static_cast<float>(-3 - 0.4));
}

TEST(D4rlTest, ReadsTheH5pyFixture) {
  const D4rlDataset d = ReadD4rl(Fixture("hopper_tiny.hdf5"));
  EXPECT_EQ(d.float_type, FloatType::kFloat32);
  ExpectFixtureValues(d);

  // metadata/*: strings, an int and the policy's weights.
  ASSERT_EQ(d.metadata.size(), 6u);
  const MetadataEntry* algorithm = d.FindMetadata("algorithm");
  ASSERT_NE(algorithm, nullptr);
  EXPECT_EQ(algorithm->kind, MetadataEntry::Kind::kString);
  EXPECT_EQ(algorithm->text, "SAC");
  const MetadataEntry* iteration = d.FindMetadata("iteration");
  ASSERT_NE(iteration, nullptr);
  EXPECT_EQ(iteration->kind, MetadataEntry::Kind::kInteger);
  EXPECT_TRUE(iteration->shape.empty());
  EXPECT_EQ(iteration->ints, std::vector<int64_t>{300});
  EXPECT_EQ(d.FindMetadata("policy/nonlinearity")->text, "relu");
  EXPECT_EQ(d.FindMetadata("policy/output_distribution")->text, "tanh_gaussian");
  const MetadataEntry* weight = d.FindMetadata("policy/fc0/weight");
  ASSERT_NE(weight, nullptr);
  EXPECT_EQ(weight->kind, MetadataEntry::Kind::kFloat);
  EXPECT_EQ(weight->shape, (std::vector<int64_t>{2, 11}));
  ASSERT_EQ(weight->floats.size(), 22u);
  EXPECT_EQ(weight->floats[13], 13 / 8.0);
  EXPECT_EQ(d.FindMetadata("policy/fc0/bias")->floats, (std::vector<double>{0.5, -0.5}));
}

TEST(D4rlTest, ReadsFloat64Files) {
  const D4rlDataset d = ReadD4rl(Fixture("hopper_tiny_f64.hdf5"));
  EXPECT_EQ(d.float_type, FloatType::kFloat64);
  ExpectFixtureValues(d);
  EXPECT_TRUE(d.metadata.empty());
}

TEST(D4rlTest, QLearningViewDropsTimeoutsAndTakesTheNextRow) {
  const D4rlDataset d = ReadD4rl(Fixture("hopper_tiny.hdf5"));
  const TransitionStore q = QLearningView(d);
  // Rows 0..10 (i < N - 1) without row 4 (timeout): 10 transitions out of 12 rows.
  ASSERT_EQ(q.size, 10);
  EXPECT_EQ(q.source_row, (std::vector<int64_t>{0, 1, 2, 3, 5, 6, 7, 8, 9, 10}));
  EXPECT_EQ(q.stride(), 11 + 3 + 1 + 11 + 1);
  EXPECT_EQ(q.values.size(), 10u * 27u);
  // Transition 4 is row 5: its next observation is row 6's observation, not
  // next_observations[5] (5.5 + j/100).
  EXPECT_EQ(q.observation(4)[0], 5.0f);
  EXPECT_EQ(q.next_observation(4)[0], 6.0f);
  EXPECT_EQ(q.next_observation(4)[10], static_cast<float>(6.1));
  EXPECT_EQ(q.action(4)[1], static_cast<float>(0.2 - 0.05));
  EXPECT_EQ(q.reward(4), 2.5f);
  // done = terminals[i]: only row 7 (transition 6).
  for (int64_t t = 0; t < q.size; ++t) EXPECT_EQ(q.done(t), t == 6) << t;
  // The row layout is [obs | action | reward | next obs | done] in one buffer.
  EXPECT_EQ(q.values[6 * 27 + 26], 1.0f);
  EXPECT_EQ(q.values[3 * 27 + 14], 1.5f);
}

TEST(D4rlTest, SplitsTrajectoriesAtTerminalsAndTimeouts) {
  const std::vector<Trajectory> t = SplitTrajectories(ReadD4rl(Fixture("hopper_tiny.hdf5")));
  ASSERT_EQ(t.size(), 3u);
  EXPECT_EQ(t[0].begin, 0);
  EXPECT_EQ(t[0].end, 5);
  EXPECT_TRUE(t[0].timed_out);
  EXPECT_DOUBLE_EQ(t[0].total_return, (0 + 1 + 2 + 3 + 4) / 2.0);
  EXPECT_EQ(t[1].begin, 5);
  EXPECT_EQ(t[1].end, 8);
  EXPECT_TRUE(t[1].terminated);
  EXPECT_DOUBLE_EQ(t[1].total_return, (5 + 6 + 7) / 2.0);
  EXPECT_EQ(t[2].length(), 4);
  EXPECT_FALSE(t[2].terminated || t[2].timed_out);
  EXPECT_DOUBLE_EQ(t[2].total_return, (8 + 9 + 10 + 11) / 2.0);
}

TEST(D4rlTest, InfoReportsKeysCountsAndReturns) {
  const std::string info = DatasetInfo(Fixture("hopper_tiny.hdf5"));
  EXPECT_NE(info.find("  observations  (12, 11)  float32\n"), std::string::npos) << info;
  EXPECT_NE(info.find("  rewards  (12,)  float32\n"), std::string::npos) << info;
  EXPECT_NE(info.find("  terminals  (12,)  bool\n"), std::string::npos) << info;
  EXPECT_NE(info.find("  metadata/algorithm  scalar  string\n"), std::string::npos) << info;
  EXPECT_NE(info.find("  metadata/iteration  scalar  int64\n"), std::string::npos) << info;
  EXPECT_NE(info.find("rows: 12 (observation 11, action 3, float32)\n"), std::string::npos);
  EXPECT_NE(info.find("content checksum: none (not written by seer)\n"), std::string::npos)
      << info;
  EXPECT_NE(info.find("qlearning transitions: 10\n"), std::string::npos) << info;
  EXPECT_NE(info.find("trajectories: 3\n"), std::string::npos) << info;
  EXPECT_NE(info.find("terminals: 1\n"), std::string::npos) << info;
  EXPECT_NE(info.find("timeouts: 1\n"), std::string::npos) << info;
  EXPECT_NE(info.find("return: min 5, median 9, max 19\n"), std::string::npos) << info;
}

TEST(D4rlTest, WrittenFileHasTheFixtureStructure) {
  for (const char* name : {"hopper_tiny.hdf5", "hopper_tiny_f64.hdf5"}) {
    const D4rlDataset d = ReadD4rl(Fixture(name));
    const std::string out = TempPath(std::string("written_") + name);
    WriteD4rl(out, d);
    // Same groups, datasets and shapes as h5ls -r sees them (Debian's hdf5-tools)...
    const std::string h5ls_fixture = Shell("h5ls -r '" + Fixture(name) + "' 2>&1");
    EXPECT_NE(h5ls_fixture.find("/terminals"), std::string::npos) << h5ls_fixture;
    EXPECT_EQ(Shell("h5ls -r '" + out + "' 2>&1"), h5ls_fixture) << name;
    // ... the same dtypes (bools as enums of int8, floats of the file's width)...
    EXPECT_EQ(KeysBlock(out), KeysBlock(Fixture(name))) << name;
    EXPECT_NE(Shell("h5dump -H -d terminals '" + out + "'").find("\"TRUE\"             1;"),
              std::string::npos);
    // ... gzip-compressed chunks...
    EXPECT_NE(Shell("h5dump -p -H -d observations '" + out + "'").find("DEFLATE"),
              std::string::npos);
    // ... and the same contents.
    const D4rlDataset back = ReadD4rl(out);
    ExpectFixtureValues(back);
    EXPECT_EQ(back.float_type, d.float_type);
    ASSERT_EQ(back.metadata.size(), d.metadata.size());
    for (size_t i = 0; i < d.metadata.size(); ++i) {
      EXPECT_EQ(back.metadata[i].name, d.metadata[i].name);
      EXPECT_EQ(back.metadata[i].text, d.metadata[i].text);
      EXPECT_EQ(back.metadata[i].ints, d.metadata[i].ints);
      EXPECT_EQ(back.metadata[i].floats, d.metadata[i].floats);
      EXPECT_EQ(back.metadata[i].shape, d.metadata[i].shape);
    }
    std::filesystem::remove(out);
  }
}

// Writing is reproducible: no creation times in object headers (HDF5's seconds clock would
// otherwise make two writes a second apart differ), so equal data gives equal files.
TEST(D4rlTest, SameDataGivesTheSameBytes) {
  const D4rlDataset d = ReadD4rl(Fixture("hopper_tiny.hdf5"));
  const std::string a = TempPath("same_a.hdf5"), b = TempPath("same_b.hdf5");
  WriteD4rl(a, d);
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));
  WriteD4rl(b, d);
  EXPECT_EQ(ReadFile(a), ReadFile(b));
  std::filesystem::remove(a);
  std::filesystem::remove(b);
}

TEST(D4rlTest, WriteRejectsBadDataAndLeavesNoFile) {
  D4rlDataset d = ReadD4rl(Fixture("hopper_tiny.hdf5"));
  const std::string out = TempPath("rejected.hdf5");
  std::filesystem::remove(out);
  d.rewards[3] = std::numeric_limits<float>::quiet_NaN();
  try {
    WriteD4rl(out, d);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("rewards"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(out));
  d.rewards[3] = 1.5f;
  d.terminals.pop_back();
  EXPECT_THROW(WriteD4rl(out, d), Error);
  EXPECT_FALSE(std::filesystem::exists(out));
  // An unwritable place names the path.
  d.terminals.push_back(0);
  try {
    WriteD4rl("/nonexistent-dir/x.hdf5", d);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/x.hdf5"), std::string::npos);
  }
}

TEST(D4rlTest, DimensionsOfAnotherTaskAreRejected) {
  const std::string path = Fixture("hopper_tiny.hdf5");
  const D4rlDataset d = ReadD4rl(path);
  ExpectDimensions(d, 11, 3, path, "gym-hopper");
  try {
    ExpectDimensions(d, 17, 6, path, "gym-walker2d");
    FAIL() << "no error";
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
    EXPECT_NE(msg.find("observations of 11 and actions of 3 values, task gym-walker2d has 17 and 6"),
              std::string::npos)
        << msg;
  }
}

// Each bad file stops with an error naming the file and the key.
struct BadCase {
  const char* file;
  const char* key;
  const char* what;
};

void PrintTo(const BadCase& c, std::ostream* os) { *os << c.file; }

class BadInputTest : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadInputTest, NamesFileAndKey) {
  const BadCase& c = GetParam();
  const std::string path = Fixture(c.file);
  try {
    ReadD4rl(path);
    FAIL() << "no error for " << c.file;
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
    EXPECT_NE(msg.find(c.key), std::string::npos) << msg;
    EXPECT_NE(msg.find(c.what), std::string::npos) << msg;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Files, BadInputTest,
    ::testing::Values(
        BadCase{"bad_no_layout.hdf5", "observations", "not a D4RL-layout file"},
        BadCase{"bad_missing_actions.hdf5", "actions", "missing key"},
        BadCase{"bad_rewards_shape.hdf5", "'rewards'", "shape (12, 1), expected (12,)"},
        BadCase{"bad_rows.hdf5", "'actions'", "shape (11, 3)"},
        BadCase{"bad_rewards_dtype.hdf5", "'rewards'", "dtype int32"},
        BadCase{"bad_terminals_dtype.hdf5", "'terminals'", "dtype float32, expected bool"},
        BadCase{"bad_nan.hdf5", "'observations'", "non-finite value nan at row 3, column 2"},
        BadCase{"bad_inf.hdf5", "'rewards'", "non-finite value inf at row 5"},
        BadCase{"make_fixtures.py", "", "not an HDF5 file"},
        BadCase{"no_such_file.hdf5", "", "no such file"}),
    [](const auto& info) {
      std::string n = info.param.file;
      n = n.substr(0, n.find('.'));
      return n;
    });

}  // namespace
}  // namespace seer::data

namespace seer::data {
namespace {

// A file that makes libhdf5 1.10.8 overflow a heap buffer (found by fuzz_hdf5; kept in
// fuzz/regressions/hdf5/). It is decoded in a child process, so the caller gets a seer::Error
// naming the file, whatever the library does in the child (crash, abort, garbage).
std::string Regression(const std::string& name) {
  const char* root = std::getenv("SEER_SOURCE_DIR");
  return std::string(root != nullptr ? root : ".") + "/fuzz/regressions/hdf5/" + name;
}

// Both readers refuse `path` with a seer::Error; ReadD4rl's names the file.
void ExpectRejectedNamingTheFile(const std::string& path) {
  try {
    (void)ReadD4rl(path);
    ADD_FAILURE() << "read a corrupt file";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)DatasetInfo(path), Error);
}

TEST(D4rl, LibraryCrashOnACorruptFileIsAnError) {
  ExpectRejectedNamingTheFile(Regression("h5t_copy_heap_overflow"));
  // The fixture still reads (the child's result arrives whole).
  const D4rlDataset d = ReadD4rl(Fixture("hopper_tiny.hdf5"));
  EXPECT_GT(d.rows, 0);
}

}  // namespace
}  // namespace seer::data

namespace seer::data {
namespace {

// A 35 KB file on which libhdf5 allocates and fills 1.6 GB twice while it reads one string
// (found by fuzz_hdf5 as a 10 s timeout; fuzz/regressions/hdf5/). Without a memory limit the
// read succeeds after seconds; the child's limit (512 MiB for a file this small) makes the
// library's allocation fail, and the caller gets an error naming the file.
TEST(D4rl, FileThatMakesTheLibraryAllocateGigabytesIsAnError) {
  const std::string path = Regression("global_heap_allocates_gigabytes");
  const ReaderLimits limits = DefaultReaderLimits(path);
  EXPECT_EQ(limits.memory_bytes, (int64_t{512} << 20) + 64 * 35520);
  ExpectRejectedNamingTheFile(path);
}

// A path that never answers (a FIFO without a writer: the child blocks opening it) is stopped
// at the deadline: the child is killed and the caller gets an error, not a hang.
TEST(D4rl, ReaderPastItsDeadlineIsStoppedWithAnError) {
  const std::string fifo = TempPath("never_written.hdf5");
  std::filesystem::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  try {
    (void)ReadD4rl(fifo, {.seconds = 0.3});
    FAIL() << "read a FIFO";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("did not finish within 0.3 s"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW((void)DatasetInfo(fifo, {.seconds = 0.3}), Error);
  std::filesystem::remove(fifo);
}

// A valid file whose values need more memory than the limit: the child's allocation fails and
// the error says so, naming the file.
TEST(D4rl, ReaderPastItsMemoryLimitIsAnError) {
  const int64_t rows = 200000;  // 200k x 11 floats: 8.8 MB of observations
  const std::string path = TempPath("memory_limit.hdf5");
  // Written by a child process, so that this process's heap never held (and freed) the data:
  // the reader's child could otherwise reuse that free memory without mapping any.
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    D4rlDataset d = ReadD4rl(Fixture("hopper_tiny.hdf5"));
    d.rows = rows;
    d.observations.assign(rows * d.obs_dim, 0.5f);
    d.next_observations.clear();
    d.actions.assign(rows * d.act_dim, 0.1f);
    d.rewards.assign(rows, 1.0f);
    d.terminals.assign(rows, 0);
    d.timeouts.assign(rows, 0);
    d.qpos.clear();
    d.qvel.clear();
    d.nq = d.nv = 0;
    d.action_log_probs.clear();
    d.float_type = FloatType::kFloat32;
    WriteD4rl(path, d, {.gzip_level = 0});
    _exit(0);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  // Limited first: the child's allocations then cannot reuse memory that this process freed.
  try {
    (void)ReadD4rl(path, {.memory_bytes = 2 << 20});
    FAIL() << "read past a 2 MiB limit";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find("memory"), std::string::npos) << what;
  }
  EXPECT_EQ(ReadD4rl(path).rows, rows);  // the default limit leaves room
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace seer::data

namespace seer::data {
namespace {

// HDF5 checks no column's bytes: a flipped bit inside the observations is a valid file with
// another value. seer's files carry ContentChecksum, so the read is an error; files from
// elsewhere (the h5py fixtures) carry none and read as before.
TEST(D4rl, FlippedBitInAColumnOfASeerFileIsAnError) {
  D4rlDataset d = ReadD4rl(Fixture("hopper_tiny.hdf5"));
  EXPECT_EQ(d.stored_checksum, "");
  d.float_type = FloatType::kFloat32;
  d.observations[7] = 1234.5f;
  const std::string path = TempPath("flipped.hdf5");
  WriteD4rl(path, d, {.gzip_level = 0});
  const D4rlDataset back = ReadD4rl(path);
  EXPECT_EQ(back.stored_checksum, ContentChecksum(d));
  EXPECT_EQ(ContentChecksum(back), ContentChecksum(d));

  std::string bytes = ReadTextFile(path);
  const float marker = 1234.5f;
  const size_t at = bytes.find(std::string(reinterpret_cast<const char*>(&marker), 4));
  ASSERT_NE(at, std::string::npos);
  bytes[at] ^= 1;  // 1234.5 becomes 1234.50012: still a finite float32
  WriteFileAtomic(path, bytes);
  try {
    (void)ReadD4rl(path);
    FAIL() << "read a damaged file";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path + ": its values do not match the checksum"), std::string::npos)
        << what;
  }
  EXPECT_THROW((void)DatasetInfo(path), Error);
}

TEST(D4rl, InfoShowsTheVerifiedChecksumOfASeerFile) {
  const D4rlDataset d = ReadD4rl(Fixture("hopper_tiny.hdf5"));
  const std::string path = TempPath("with_checksum.hdf5");
  WriteD4rl(path, d, {.gzip_level = 0});
  const std::string info = DatasetInfo(path);
  EXPECT_NE(info.find("content checksum: " + ContentChecksum(d) +
                      " (seer_content_xxh64, verified)\n"),
            std::string::npos)
      << info;
}

}  // namespace
}  // namespace seer::data
