#include "seer/envs/mujoco/video.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "seer/core/error.h"
#include "seer/envs/registry.h"

namespace seer {
namespace {

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("seer_video_test_" + name)).string();
}

TEST(VideoTest, WritesAnAnimatedWebp) {
  auto env = MakeEnv("dmc-cheetah-run");
  VideoOptions options;
  options.seed = 3;
  options.width = 64;
  options.height = 48;
  options.frames = 6;
  const std::string path = TempPath("cheetah.webp");
  const VideoSummary summary = RecordVideo(*env, options, path);
  EXPECT_EQ(summary.frames, 6);
  // Cheetah steps are 0.01 s: real time at 50 fps shows every second step.
  EXPECT_EQ(summary.step_stride, 2);
  EXPECT_DOUBLE_EQ(summary.fps, 50.0);
  EXPECT_EQ(summary.steps, 10);
  const std::string bytes = ReadFile(path);
  ASSERT_GT(bytes.size(), 12u);
  EXPECT_EQ(bytes.substr(0, 4), "RIFF");
  EXPECT_EQ(bytes.substr(8, 4), "WEBP");
  EXPECT_NE(bytes.find("ANIM"), std::string::npos);
  EXPECT_NE(bytes.find("ANMF"), std::string::npos);
  std::filesystem::remove(path);
}

TEST(VideoTest, StopsAtTheEpisodeEnd) {
  auto env = MakeEnv("sokoban-push-5x5-1");
  VideoOptions options;
  options.width = options.height = 20;
  const std::string path = TempPath("sokoban.webp");
  const VideoSummary summary = RecordVideo(*env, options, path);
  EXPECT_LE(summary.steps, 120);
  EXPECT_EQ(summary.frames, summary.steps + 1);
  std::filesystem::remove(path);
}

TEST(VideoTest, RejectsBadOptions) {
  auto env = MakeEnv("dmc-walker-walk");
  VideoOptions options;
  options.width = options.height = 16;
  options.frames = 2;
  options.policy = "clever";
  EXPECT_THROW(RecordVideo(*env, options, TempPath("bad.webp")), Error);
  options.policy = "random";
  options.camera = "nowhere";
  EXPECT_THROW(RecordVideo(*env, options, TempPath("bad.webp")), Error);
  EXPECT_THROW(AnimatedWebpWriter(0, 10, 10.0), Error);
  AnimatedWebpWriter writer(8, 8, 10.0);
  EXPECT_THROW(writer.Add(Image(4, 4)), Error);
}

}  // namespace
}  // namespace seer
