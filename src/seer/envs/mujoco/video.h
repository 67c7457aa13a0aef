// Clips for human labellers: animated WebP encoding, and recording an env under a policy.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "seer/core/env.h"
#include "seer/core/image.h"

namespace seer {

// Encodes frames of one size into an animated WebP (lossy, looping).
class AnimatedWebpWriter {
 public:
  // `quality` is libwebp's 0..100 lossy quality.
  AnimatedWebpWriter(int width, int height, double fps, float quality = 80.0f);
  ~AnimatedWebpWriter();
  AnimatedWebpWriter(const AnimatedWebpWriter&) = delete;
  AnimatedWebpWriter& operator=(const AnimatedWebpWriter&) = delete;

  // Appends a frame shown for 1/fps seconds.
  void Add(const Image& frame);
  int num_frames() const { return frames_; }
  // Writes the clip to `path` atomically; throws seer::Error naming the file on failure.
  void Finish(const std::string& path);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int width_, height_;
  double fps_;
  int frames_ = 0;
};

struct VideoOptions {
  uint64_t seed = 0;              // seeds the env's episode stream and the policy
  std::string policy = "random";  // "random" (uniform actions) or "zero" (Box actions only)
  int width = 480;
  int height = 480;
  std::string camera;  // DMC tasks: camera name; empty for the task's default
  double fps = 0;      // 0: real time at up to 50 fps (DMC), 10 fps otherwise
  int frames = 0;      // 0: until the episode ends
  // A trained policy (`seer env video --actor`): when set, it acts instead of `policy`, with
  // draws from the video's policy stream.
  std::function<Action(const ObsView&, Rng&)> act;
};

struct VideoSummary {
  int frames = 0;
  int steps = 0;
  double fps = 0;
  int step_stride = 1;  // env steps per frame
  double episode_return = 0;
  std::string end;  // how the clip ended
};

// Plays one episode of `env` under the policy, rendering every step_stride-th step (starting
// with the initial state), and writes an animated WebP to `path`.
VideoSummary RecordVideo(Env& env, const VideoOptions& options, const std::string& path);

}  // namespace seer
