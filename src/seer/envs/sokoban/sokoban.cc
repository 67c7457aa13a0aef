#include "seer/envs/sokoban/sokoban.h"

#include <algorithm>
#include <cctype>
#include <cstdio>

#include "seer/core/bytes.h"
#include "seer/core/error.h"

namespace seer {
namespace {

constexpr uint8_t kWall = Code(SokobanCell::kWall);
constexpr uint8_t kFloor = Code(SokobanCell::kFloor);
constexpr uint8_t kTarget = Code(SokobanCell::kTarget);
constexpr uint8_t kBoxOnTarget = Code(SokobanCell::kBoxOnTarget);
constexpr uint8_t kBox = Code(SokobanCell::kBox);
constexpr uint8_t kPlayer = Code(SokobanCell::kPlayer);
constexpr uint8_t kPlayerOnTarget = Code(SokobanCell::kPlayerOnTarget);

// tiny_rgb_array colours, indexed by cell code (0..6).
constexpr uint8_t kColours[7][3] = {
    {0, 0, 0},        // wall
    {243, 248, 238},  // floor
    {254, 126, 125},  // empty target
    {254, 95, 56},    // box on target
    {142, 121, 56},   // box off target
    {160, 212, 56},   // player
    {219, 212, 56},   // player on target
};

// Rewards of gym-sokoban.
constexpr double kPenaltyForStep = -0.1;
constexpr double kRewardBoxOnTarget = 1.0;
constexpr double kPenaltyBoxOffTarget = -1.0;
constexpr double kRewardFinished = 10.0;

// (drow, dcol) of action % 4: up, down, left, right.
constexpr int kDirections[4][2] = {{-1, 0}, {1, 0}, {0, -1}, {0, 1}};

bool IsFree(uint8_t c) { return c == kFloor || c == kTarget; }
bool IsBox(uint8_t c) { return c == kBoxOnTarget || c == kBox; }

std::string DescribeChar(char c) {
  if (std::isprint(static_cast<unsigned char>(c))) return std::string("'") + c + "'";
  char buf[16];
  std::snprintf(buf, sizeof(buf), "0x%02x", static_cast<unsigned char>(c));
  return buf;
}

SokobanTask MakeTask(int dim, int boxes) {
  const std::string size = std::to_string(dim) + "x" + std::to_string(dim);
  SokobanTask t;
  t.name = "sokoban-push-" + size + "-" + std::to_string(boxes);
  t.dim = dim;
  t.num_boxes = boxes;
  t.description = "Sokoban " + size + ", " + std::to_string(boxes) +
                  (boxes == 1 ? " box, " : " boxes, ") + std::to_string(t.max_steps) +
                  " steps (gym-sokoban Push-" + size + "-" + std::to_string(boxes) + ")";
  return t;
}

}  // namespace

const std::vector<SokobanTask>& SokobanTasks() {
  static const std::vector<SokobanTask> tasks = {MakeTask(5, 1), MakeTask(5, 2), MakeTask(6, 1),
                                                 MakeTask(6, 2), MakeTask(7, 1), MakeTask(7, 2)};
  return tasks;
}

SokobanEnv::SokobanEnv(SokobanTask task)
    : task_(std::move(task)),
      spec_{task_.name, Box(0.0f, 1.0f, {task_.dim, task_.dim, 3}, DType::kUint8),
            Discrete(kSokobanNumActions), task_.max_steps},
      obs_(static_cast<size_t>(task_.dim) * task_.dim * 3, 0) {
  SEER_CHECK(task_.dim >= 3 && task_.num_boxes >= 1 && task_.max_steps >= 1)
      << "bad Sokoban task " << task_.name;
  room_.num_boxes = task_.num_boxes;
}

// ---- Episodes -------------------------------------------------------------------------------

TimeStep SokobanEnv::DoReset(uint64_t episode_seed) {
  room_ =
      generator_.Generate(task_.dim, task_.dim, task_.num_boxes, episode_seed, &generation_stats_);
  return StartEpisode();
}

TimeStep SokobanEnv::StartEpisode() {
  player_ = static_cast<int>(std::find(room_.state.begin(), room_.state.end(), kPlayer) -
                             room_.state.begin());
  num_env_steps_ = 0;
  boxes_on_target_ = 0;  // as gym-sokoban's reset, whatever the room
  started_ = true;
  terminated_ = truncated_ = false;
  PaintAll();
  return MakeTimeStep(0.0);
}

TimeStep SokobanEnv::Step(const Action& action) {
  const int64_t a = action.index;
  if (a < 0 || a >= kSokobanNumActions) {
    throw Error(spec_.name + ": invalid action " + std::to_string(a) + " (valid actions are 0.." +
                std::to_string(kSokobanNumActions - 1) +
                ": push up/down/left/right, move up/down/left/right)");
  }
  if (!started_) throw Error(spec_.name + ": Step called before Reset");
  if (terminated_ || truncated_) {
    throw Error(spec_.name + ": Step called after the episode ended (" +
                (terminated_ ? "terminated" : "truncated") + " at step " +
                std::to_string(num_env_steps_) + "); call Reset first");
  }
  ++num_env_steps_;

  const int h = room_.height, w = room_.width;
  const int dr = kDirections[a % 4][0], dc = kDirections[a % 4][1];
  const int offset = dr * w + dc;
  const int row = player_ / w, col = player_ % w;
  if (a <= static_cast<int64_t>(SokobanAction::kPushRight)) {
    // Push: the box in front moves one cell on if that cell is free; without a pushable box the
    // push acts as a move. A box cell beyond the grid blocks everything.
    const int box_row = row + 2 * dr, box_col = col + 2 * dc;
    if (box_row >= 0 && box_row < h && box_col >= 0 && box_col < w) {
      const int next = player_ + offset, box_next = next + offset;
      if (IsBox(room_.state[next]) && IsFree(room_.state[box_next])) {
        room_.state[player_] = room_.fixed[player_];
        room_.state[next] = kPlayer;
        room_.state[box_next] = room_.fixed[box_next] == kTarget ? kBoxOnTarget : kBox;
        PaintCell(player_);
        PaintCell(next);
        PaintCell(box_next);
        player_ = next;
      } else {
        Move(offset);
      }
    }
  } else if (row + dr >= 0 && row + dr < h && col + dc >= 0 && col + dc < w) {
    Move(offset);
  }

  // Reward bookkeeping of gym-sokoban's _calc_reward.
  double reward = kPenaltyForStep;
  const int boxes_on_target = CountBoxesOnTarget();
  if (boxes_on_target > boxes_on_target_) {
    reward += kRewardBoxOnTarget;
  } else if (boxes_on_target < boxes_on_target_) {
    reward += kPenaltyBoxOffTarget;
  }
  boxes_on_target_ = boxes_on_target;
  terminated_ = boxes_on_target == room_.num_boxes;
  if (terminated_) reward += kRewardFinished;
  truncated_ = !terminated_ && num_env_steps_ >= task_.max_steps;
  return MakeTimeStep(reward);
}

bool SokobanEnv::Move(int offset) {
  const int next = player_ + offset;
  if (!IsFree(room_.state[next])) return false;
  room_.state[player_] = room_.fixed[player_];
  room_.state[next] = kPlayer;
  PaintCell(player_);
  PaintCell(next);
  player_ = next;
  return true;
}

int SokobanEnv::CountBoxesOnTarget() const {
  int visible_targets = 0;
  for (size_t i = 0; i < room_.state.size(); ++i) {
    visible_targets +=
        room_.state[i] == kTarget || (room_.state[i] == kPlayer && room_.fixed[i] == kTarget);
  }
  return room_.num_boxes - visible_targets;
}

TimeStep SokobanEnv::MakeTimeStep(double reward) const {
  TimeStep ts;
  ts.observation.dtype = DType::kUint8;
  ts.observation.u8 = obs_.data();
  ts.observation.size = static_cast<int64_t>(obs_.size());
  ts.reward = reward;
  ts.terminated = terminated_;
  ts.truncated = truncated_;
  ts.info.success = terminated_;
  return ts;
}

// ---- Rendering ------------------------------------------------------------------------------

uint8_t SokobanEnv::ShownCode(int i) const {
  const uint8_t c = room_.state[i];
  return c == kPlayer && room_.fixed[i] == kTarget ? kPlayerOnTarget : c;
}

void SokobanEnv::PaintCell(int i) { std::copy_n(kColours[ShownCode(i)], 3, &obs_[i * 3]); }

void SokobanEnv::PaintAll() {
  if (room_.state.size() * 3 != obs_.size()) return;
  for (int i = 0; i < static_cast<int>(room_.state.size()); ++i) PaintCell(i);
}

Image SokobanEnv::Render(int width, int height) const {
  if (width < 1 || height < 1) {
    throw Error(spec_.name + ": Render needs a positive size, got " + std::to_string(width) + "x" +
                std::to_string(height));
  }
  // Nearest-neighbour scaling of the tiny image.
  Image image(width, height);
  const int h = task_.dim, w = task_.dim;
  for (int y = 0; y < height; ++y) {
    const int r = static_cast<int>(static_cast<int64_t>(y) * h / height);
    for (int x = 0; x < width; ++x) {
      const int c = static_cast<int>(static_cast<int64_t>(x) * w / width);
      std::copy_n(&obs_[(r * w + c) * 3], 3, image.pixel(x, y));
    }
  }
  return image;
}

// ---- Text notation --------------------------------------------------------------------------

std::string SokobanEnv::ToText() const {
  std::string text;
  for (int r = 0; r < room_.height; ++r) {
    for (int c = 0; c < room_.width; ++c) {
      const int i = r * room_.width + c;
      const bool target = room_.fixed[i] == kTarget;
      switch (room_.state[i]) {
        case kWall:
          text += '#';
          break;
        case kPlayer:
          text += target ? '+' : '@';
          break;
        case kBox:
        case kBoxOnTarget:
          text += target ? '*' : '$';
          break;
        default:
          text += target ? '.' : ' ';
          break;
      }
    }
    text += '\n';
  }
  return text;
}

TimeStep SokobanEnv::LoadLevel(std::string_view text) {
  // Split into rows; one trailing newline (and '\r' line ends) are allowed.
  std::vector<std::string_view> lines;
  size_t start = 0;
  while (start < text.size()) {
    size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(start, end - start);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    lines.push_back(line);
    start = end + 1;
  }
  const int dim = task_.dim;
  const std::string where = spec_.name + ": LoadLevel: ";
  if (static_cast<int>(lines.size()) != dim) {
    throw Error(where + "the level has " + std::to_string(lines.size()) + " rows, the task needs " +
                std::to_string(dim));
  }

  SokobanRoom room;
  room.height = room.width = dim;
  room.num_boxes = task_.num_boxes;
  room.fixed.assign(dim * dim, kWall);
  room.state.assign(dim * dim, kWall);
  int players = 0, boxes = 0, targets = 0;
  for (int r = 0; r < dim; ++r) {
    const std::string_view line = lines[r];
    if (static_cast<int>(line.size()) != dim) {
      throw Error(where + "line " + std::to_string(r + 1) + " has " + std::to_string(line.size()) +
                  " columns, the task needs " + std::to_string(dim));
    }
    for (int c = 0; c < dim; ++c) {
      uint8_t fixed, state;
      switch (line[c]) {
        case '#':
          fixed = kWall, state = kWall;
          break;
        case ' ':
          fixed = kFloor, state = kFloor;
          break;
        case '.':
          fixed = kTarget, state = kTarget;
          break;
        case '$':
          fixed = kFloor, state = kBox;
          break;
        case '*':
          fixed = kTarget, state = kBoxOnTarget;
          break;
        case '@':
          fixed = kFloor, state = kPlayer;
          break;
        case '+':
          fixed = kTarget, state = kPlayer;
          break;
        default:
          throw Error(where + "line " + std::to_string(r + 1) + ", column " +
                      std::to_string(c + 1) + ": invalid character " + DescribeChar(line[c]) +
                      " (expected one of '#', ' ', '.', '$', '*', '@', '+')");
      }
      room.fixed[r * dim + c] = fixed;
      room.state[r * dim + c] = state;
      players += state == kPlayer;
      boxes += IsBox(state);
      targets += fixed == kTarget;
    }
  }
  if (players != 1) {
    throw Error(where + "the level needs exactly one player, it has " + std::to_string(players));
  }
  if (boxes != task_.num_boxes || targets != task_.num_boxes) {
    throw Error(where + "the level has " + std::to_string(boxes) + " boxes and " +
                std::to_string(targets) + " targets, the task needs " +
                std::to_string(task_.num_boxes) + " of each");
  }
  room_ = std::move(room);
  return StartEpisode();
}

std::vector<int64_t> SokobanEnv::ParseLurd(std::string_view moves) {
  std::vector<int64_t> actions;
  for (size_t i = 0; i < moves.size(); ++i) {
    SokobanAction a;
    switch (moves[i]) {
      case 'u':
        a = SokobanAction::kMoveUp;
        break;
      case 'd':
        a = SokobanAction::kMoveDown;
        break;
      case 'l':
        a = SokobanAction::kMoveLeft;
        break;
      case 'r':
        a = SokobanAction::kMoveRight;
        break;
      case 'U':
        a = SokobanAction::kPushUp;
        break;
      case 'D':
        a = SokobanAction::kPushDown;
        break;
      case 'L':
        a = SokobanAction::kPushLeft;
        break;
      case 'R':
        a = SokobanAction::kPushRight;
        break;
      default:
        if (std::isspace(static_cast<unsigned char>(moves[i]))) continue;
        throw Error("LURD moves: invalid character " + DescribeChar(moves[i]) + " at position " +
                    std::to_string(i + 1) + " (expected l, u, r, d to move, L, U, R, D to push)");
    }
    actions.push_back(static_cast<int64_t>(a));
  }
  return actions;
}

// ---- State ----------------------------------------------------------------------------------

std::vector<uint8_t> SokobanEnv::DoState() const {
  ByteWriter w;
  w.Put<int32_t>(room_.height);
  w.Put<int32_t>(room_.width);
  w.Put<int32_t>(room_.num_boxes);
  w.PutVector(room_.fixed);
  w.PutVector(room_.state);
  w.Put<int32_t>(player_);
  w.Put<int32_t>(num_env_steps_);
  w.Put<int32_t>(boxes_on_target_);
  w.Put<uint8_t>(started_);
  w.Put<uint8_t>(terminated_);
  w.Put<uint8_t>(truncated_);
  return w.Take();
}

TimeStep SokobanEnv::DoRestore(std::span<const uint8_t> data) {
  // Read and check everything into locals first, so bad data leaves the env unchanged.
  ByteReader r(data, spec_.name + " state");
  SokobanRoom room;
  room.height = r.Get<int32_t>();
  room.width = r.Get<int32_t>();
  room.num_boxes = r.Get<int32_t>();
  room.fixed = r.GetVector<uint8_t>();
  room.state = r.GetVector<uint8_t>();
  const int player = r.Get<int32_t>();
  const int steps = r.Get<int32_t>();
  const int boxes_on_target = r.Get<int32_t>();
  const uint8_t started = r.Get<uint8_t>();
  const uint8_t terminated = r.Get<uint8_t>();
  const uint8_t truncated = r.Get<uint8_t>();
  r.ExpectEnd();

  const std::string bad = spec_.name + " state: ";
  const size_t n = static_cast<size_t>(task_.dim) * task_.dim;
  // A never-started env has an empty room.
  const size_t cells = started || !room.fixed.empty() ? n : 0;
  if ((cells > 0 && (room.height != task_.dim || room.width != task_.dim)) ||
      room.num_boxes != task_.num_boxes || room.fixed.size() != cells ||
      room.state.size() != cells) {
    throw Error(bad + "room size does not match the task");
  }
  int players = 0, boxes = 0;
  for (size_t i = 0; i < cells; ++i) {
    const uint8_t f = room.fixed[i], s = room.state[i];
    const bool ok = f <= kTarget && s <= kPlayer && (f == kWall) == (s == kWall) &&
                    (s != kTarget || f == kTarget) && (s != kBoxOnTarget || f == kTarget) &&
                    (s != kBox || f == kFloor);
    if (!ok) throw Error(bad + "invalid cell " + std::to_string(i));
    players += s == kPlayer;
    boxes += IsBox(s);
  }
  if (started > 1 || terminated > 1 || truncated > 1 || (terminated && truncated)) {
    throw Error(bad + "invalid episode flags");
  }
  if (started) {
    if (players != 1 || boxes != task_.num_boxes || player < 0 || player >= static_cast<int>(n) ||
        room.state[player] != kPlayer || steps < 0 || steps > task_.max_steps ||
        boxes_on_target < 0 || boxes_on_target > task_.num_boxes) {
      throw Error(bad + "inconsistent room or counters");
    }
  }

  room_ = std::move(room);
  player_ = player;
  num_env_steps_ = steps;
  boxes_on_target_ = boxes_on_target;
  started_ = started;
  terminated_ = terminated;
  truncated_ = truncated;
  if (started_) {
    PaintAll();
  } else {
    std::fill(obs_.begin(), obs_.end(), 0);
  }
  return MakeTimeStep(0.0);
}

}  // namespace seer
