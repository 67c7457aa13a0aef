// Sokoban Push-NxN-K tasks: gym-sokoban's SokobanEnv as wrapped by TER/SEER.
//
// Actions 0..7 are gym-sokoban's 1..8 (the no-op removed): push up/down/left/right, then move
// up/down/left/right. The observation is the tiny RGB image (one pixel per cell, H x W x 3 bytes,
// value byte / 255). Every step costs 0.1; a box pushed onto a target gives +1, one pushed off
// -1, and solving +10 more. The episode terminates only on success and is truncated at 120 steps.
// Each episode's room is generated from the episode seed (docs/envs/sokoban.md).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "seer/core/env.h"
#include "seer/envs/sokoban/generator.h"

namespace seer {

struct SokobanTask {
  std::string name;
  std::string description;
  int dim = 0;
  int num_boxes = 0;
  int max_steps = 120;
};

// The registered tasks, in `seer env list` order.
const std::vector<SokobanTask>& SokobanTasks();

enum class SokobanAction : int64_t {
  kPushUp = 0,
  kPushDown,
  kPushLeft,
  kPushRight,
  kMoveUp,
  kMoveDown,
  kMoveLeft,
  kMoveRight,
};
inline constexpr int64_t kSokobanNumActions = 8;

class SokobanEnv : public Env {
 public:
  explicit SokobanEnv(SokobanTask task);

  const EnvSpec& spec() const override { return spec_; }
  TimeStep Step(const Action& action) override;
  Image Render(int width, int height) const override;

  // The current room in standard Sokoban notation, one '\n'-terminated line per row:
  // '#' wall, ' ' floor, '.' target, '$' box, '*' box on target, '@' player, '+' player on target.
  std::string ToText() const;
  // Starts an episode on a hand-drawn level in that notation (for tests). The level must be
  // dim x dim with the task's number of boxes and as many targets, and exactly one player.
  TimeStep LoadLevel(std::string_view text);
  // LURD notation: l/u/r/d are moves, L/U/R/D pushes; whitespace is ignored.
  static std::vector<int64_t> ParseLurd(std::string_view moves);

  const SokobanTask& task() const { return task_; }
  int num_env_steps() const { return num_env_steps_; }
  int boxes_on_target() const { return boxes_on_target_; }
  const SokobanRoom& room() const { return room_; }
  // What the last room generation did.
  const SokobanGenerationStats& generation_stats() const { return generation_stats_; }

 protected:
  TimeStep DoReset(uint64_t episode_seed) override;
  std::vector<uint8_t> DoState() const override;
  TimeStep DoRestore(std::span<const uint8_t> state) override;

 private:
  // Starts an episode on room_ (already filled in).
  TimeStep StartEpisode();
  // Moves the player by `offset` if the cell is free; returns whether it moved.
  bool Move(int offset);
  // Boxes on targets = K - (empty targets + targets hidden by the player).
  int CountBoxesOnTarget() const;
  // Colour code of cell i as shown (6 for the player on a target).
  uint8_t ShownCode(int i) const;
  void PaintCell(int i);
  void PaintAll();
  TimeStep MakeTimeStep(double reward) const;

  SokobanTask task_;
  EnvSpec spec_;
  SokobanGenerator generator_;
  SokobanGenerationStats generation_stats_;
  SokobanRoom room_;
  int player_ = -1;  // cell index of the player
  int num_env_steps_ = 0;
  int boxes_on_target_ = 0;
  bool started_ = false;
  bool terminated_ = false;
  bool truncated_ = false;
  std::vector<uint8_t> obs_;  // H * W * 3 bytes
};

}  // namespace seer
