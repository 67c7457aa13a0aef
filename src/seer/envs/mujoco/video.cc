#include "seer/envs/mujoco/video.h"

#include <webp/encode.h>
#include <webp/mux.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <variant>
#include <vector>

#include "seer/core/error.h"
#include "seer/envs/mujoco/mujoco_env.h"

namespace seer {
namespace {

// Real-time clips of DMC tasks show at most this many frames per second.
constexpr double kMaxRealTimeFps = 50.0;
constexpr double kDefaultFps = 10.0;
// libwebp speed/size trade-off (0 fastest .. 6 smallest).
constexpr int kWebpMethod = 1;

}  // namespace

struct AnimatedWebpWriter::Impl {
  WebPAnimEncoder* encoder = nullptr;
  WebPConfig config;
  WebPPicture picture;
  bool picture_made = false;
  ~Impl() {
    if (picture_made) WebPPictureFree(&picture);
    if (encoder != nullptr) WebPAnimEncoderDelete(encoder);
  }
};

AnimatedWebpWriter::AnimatedWebpWriter(int width, int height, double fps, float quality)
    : impl_(std::make_unique<Impl>()), width_(width), height_(height), fps_(fps) {
  if (width < 1 || height < 1 || width > WEBP_MAX_DIMENSION || height > WEBP_MAX_DIMENSION) {
    throw Error("WebP: invalid clip size " + std::to_string(width) + "x" + std::to_string(height));
  }
  if (!(fps > 0.0 && fps <= 1000.0)) throw Error("WebP: invalid frame rate " + std::to_string(fps));
  WebPAnimEncoderOptions options;
  if (!WebPAnimEncoderOptionsInit(&options)) throw Error("WebP: library version mismatch");
  options.anim_params.loop_count = 0;  // loop forever
  impl_->encoder = WebPAnimEncoderNew(width, height, &options);
  if (impl_->encoder == nullptr) throw Error("WebP: cannot create the animation encoder");
  if (!WebPConfigInit(&impl_->config)) throw Error("WebP: library version mismatch");
  impl_->config.quality = quality;
  impl_->config.method = kWebpMethod;
  if (!WebPPictureInit(&impl_->picture)) throw Error("WebP: library version mismatch");
  impl_->picture.width = width;
  impl_->picture.height = height;
  impl_->picture.use_argb = 1;
  if (!WebPPictureAlloc(&impl_->picture)) throw Error("WebP: out of memory");
  impl_->picture_made = true;
}

AnimatedWebpWriter::~AnimatedWebpWriter() = default;

void AnimatedWebpWriter::Add(const Image& frame) {
  if (frame.width != width_ || frame.height != height_) {
    throw Error("WebP: frame " + std::to_string(frame.width) + "x" + std::to_string(frame.height) +
                " in a " + std::to_string(width_) + "x" + std::to_string(height_) + " clip");
  }
  Impl& r = *impl_;
  if (!WebPPictureImportRGB(&r.picture, frame.rgb.data(), width_ * 3)) {
    throw Error("WebP: cannot import a frame");
  }
  const int timestamp_ms = static_cast<int>(std::lround(frames_ * 1000.0 / fps_));
  if (!WebPAnimEncoderAdd(r.encoder, &r.picture, timestamp_ms, &r.config)) {
    throw Error(std::string("WebP: cannot encode frame ") + std::to_string(frames_) + ": " +
                WebPAnimEncoderGetError(r.encoder));
  }
  ++frames_;
}

void AnimatedWebpWriter::Finish(const std::string& path) {
  Impl& r = *impl_;
  if (frames_ == 0) throw Error(path + ": a clip needs at least one frame");
  // The end timestamp gives the last frame its duration.
  const int end_ms = static_cast<int>(std::lround(frames_ * 1000.0 / fps_));
  WebPData data;
  WebPDataInit(&data);
  if (!WebPAnimEncoderAdd(r.encoder, nullptr, end_ms, nullptr) ||
      !WebPAnimEncoderAssemble(r.encoder, &data)) {
    throw Error(path + ": WebP assembly failed: " + WebPAnimEncoderGetError(r.encoder));
  }
  // Atomic write: a temporary file beside the target, then rename.
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data.bytes), static_cast<std::streamsize>(data.size));
    out.flush();
    WebPDataClear(&data);
    if (!out) {
      std::remove(tmp.c_str());
      throw Error(path + ": cannot write the clip");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw Error(path + ": cannot write the clip: " + ec.message());
  }
}

VideoSummary RecordVideo(Env& env, const VideoOptions& options, const std::string& path) {
  if (!options.act && options.policy != "random" && options.policy != "zero") {
    throw Error("--policy: unknown policy '" + options.policy + "' (policies: random, zero)");
  }
  const auto* mujoco = dynamic_cast<const MujocoEnv*>(&env);
  if (mujoco == nullptr && !options.camera.empty()) {
    throw Error("--camera applies to MuJoCo tasks only");
  }
  // Frame rate and how many env steps each frame spans (DMC: about real time).
  VideoSummary summary;
  summary.fps = options.fps > 0 ? options.fps : kDefaultFps;
  if (mujoco != nullptr) {
    const double control_hz = 1.0 / mujoco->control_timestep();
    if (options.fps > 0) {
      summary.step_stride = std::max(1, static_cast<int>(std::lround(control_hz / options.fps)));
    } else {
      summary.step_stride = static_cast<int>(std::ceil(control_hz / kMaxRealTimeFps - 1e-9));
      summary.fps = control_hz / summary.step_stride;
    }
  }
  auto render = [&] {
    if (mujoco != nullptr) return mujoco->Render(options.width, options.height, options.camera);
    return env.Render(options.width, options.height);
  };

  // The policy's own stream, apart from the env's.
  Rng rng = Rng(options.seed).Derive("video-policy");
  const Space& space = env.spec().action;
  std::vector<float> values;
  auto next_action = [&](const ObsView& obs) -> Action {
    if (options.act) return options.act(obs, rng);
    if (const auto* d = std::get_if<Discrete>(&space)) {
      return Action::Discrete(options.policy == "zero" ? 0
                                                       : static_cast<int64_t>(rng.Below(d->n())));
    }
    const Box& box = std::get<Box>(space);
    values.assign(box.size(), 0.0f);
    for (int64_t i = 0; options.policy == "random" && i < box.size(); ++i) {
      const float lo = box.low(i), hi = box.high(i);
      values[i] = std::isfinite(lo) && std::isfinite(hi) ? static_cast<float>(rng.Uniform(lo, hi))
                                                         : static_cast<float>(rng.Normal());
    }
    return Action::Continuous(values);
  };

  AnimatedWebpWriter writer(options.width, options.height, summary.fps);
  TimeStep ts = env.Reset(options.seed);
  writer.Add(render());
  summary.end = "frame limit";
  while (options.frames <= 0 || writer.num_frames() < options.frames) {
    if (ts.done()) {
      summary.end = ts.terminated ? (ts.info.reason.empty() ? std::string("terminated")
                                                            : std::string(ts.info.reason))
                                  : "truncated at the time limit";
      break;
    }
    ts = env.Step(next_action(ts.observation));
    summary.episode_return += ts.reward;
    ++summary.steps;
    if (summary.steps % summary.step_stride == 0 || ts.done()) writer.Add(render());
  }
  summary.frames = writer.num_frames();
  writer.Finish(path);
  return summary;
}

}  // namespace seer
