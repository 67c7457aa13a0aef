#include "seer/envs/sokoban/generator.h"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <string>

#include "seer/core/error.h"

namespace seer {
namespace {

// The five 3x3 stamps of the random walk, rows top to bottom (room_utils.py `masks`).
constexpr uint8_t kMasks[5][3][3] = {
    {{0, 0, 0}, {1, 1, 1}, {0, 0, 0}}, {{0, 1, 0}, {0, 1, 0}, {0, 1, 0}},
    {{0, 0, 0}, {1, 1, 0}, {0, 1, 0}}, {{0, 0, 0}, {1, 1, 0}, {1, 1, 0}},
    {{0, 0, 0}, {0, 1, 1}, {0, 1, 0}},
};

// Walk directions, (drow, dcol), in the order of room_utils.py `directions`.
constexpr int kWalkDirections[4][2] = {{1, 0}, {0, 1}, {-1, 0}, {0, -1}};

// Reverse-play directions for action % 4: up, down, left, right (CHANGE_COORDINATES).
constexpr int kActionDirections[4][2] = {{-1, 0}, {1, 0}, {0, -1}, {0, 1}};

constexpr uint8_t kWall = Code(SokobanCell::kWall);
constexpr uint8_t kFloor = Code(SokobanCell::kFloor);
constexpr uint8_t kTarget = Code(SokobanCell::kTarget);
constexpr uint8_t kBoxOnTarget = Code(SokobanCell::kBoxOnTarget);
constexpr uint8_t kBox = Code(SokobanCell::kBox);
constexpr uint8_t kPlayer = Code(SokobanCell::kPlayer);

}  // namespace

// ---- GridSet --------------------------------------------------------------------------------

void SokobanGenerator::GridSet::Clear(int cells) {
  cells_ = cells;
  size_ = 0;
  arena_.clear();
  if (slots_.empty()) slots_.resize(1 << 12);
  // A new stamp empties every slot at once; on wrap-around the slots are really cleared.
  if (++stamp_ == 0) {
    std::fill(slots_.begin(), slots_.end(), Slot{});
    stamp_ = 1;
  }
}

uint64_t SokobanGenerator::GridSet::Hash(const uint8_t* grid) const {
  uint64_t h = 0x9e3779b97f4a7c15ULL ^ static_cast<uint64_t>(cells_);
  int i = 0;
  for (; i + 8 <= cells_; i += 8) {
    uint64_t word;
    std::memcpy(&word, grid + i, 8);
    h = (h ^ word) * 0xff51afd7ed558ccdULL;
    h ^= h >> 32;
  }
  uint64_t tail = 0;
  for (int j = 0; i < cells_; ++i, ++j) tail |= static_cast<uint64_t>(grid[i]) << (8 * j);
  h = (h ^ tail) * 0xc4ceb9fe1a85ec53ULL;
  return h ^ (h >> 29);
}

size_t SokobanGenerator::GridSet::Find(const uint8_t* grid, uint64_t hash) const {
  const size_t mask = slots_.size() - 1;
  for (size_t i = hash & mask;; i = (i + 1) & mask) {
    const Slot& s = slots_[i];
    if (s.stamp != stamp_) return i;
    if (s.hash == hash &&
        std::memcmp(arena_.data() + static_cast<size_t>(s.index) * cells_, grid, cells_) == 0) {
      return i;
    }
  }
}

bool SokobanGenerator::GridSet::Contains(const uint8_t* grid) const {
  return slots_[Find(grid, Hash(grid))].stamp == stamp_;
}

bool SokobanGenerator::GridSet::Insert(const uint8_t* grid) {
  const uint64_t hash = Hash(grid);
  size_t i = Find(grid, hash);
  if (slots_[i].stamp == stamp_) return false;
  if (static_cast<size_t>(size_ + 1) * 2 > slots_.size()) {
    Grow();
    i = Find(grid, hash);
  }
  slots_[i] = Slot{stamp_, static_cast<uint32_t>(size_), hash};
  arena_.insert(arena_.end(), grid, grid + cells_);
  ++size_;
  return true;
}

void SokobanGenerator::GridSet::Grow() {
  // Re-insert the live slots into a table twice the size.
  std::vector<Slot> old = std::move(slots_);
  slots_.assign(old.size() * 2, Slot{});
  const size_t mask = slots_.size() - 1;
  for (const Slot& s : old) {
    if (s.stamp != stamp_) continue;
    size_t i = s.hash & mask;
    while (slots_[i].stamp == stamp_) i = (i + 1) & mask;
    slots_[i] = s;
  }
}

// ---- Generation -----------------------------------------------------------------------------

void SokobanGenerator::Topology(Rng& rng) {
  // Random walk: keep a direction, change it with probability 0.35, and stamp a random mask
  // around each visited cell (the start cell itself is not stamped).
  std::fill(room_.begin(), room_.end(), kWall);
  const int num_steps = static_cast<int>(1.7 * (h_ + w_));
  int dir = static_cast<int>(rng.Below(4));
  int row = static_cast<int>(rng.IntInclusive(1, h_ - 1));
  int col = static_cast<int>(rng.IntInclusive(1, w_ - 1));
  for (int s = 0; s < num_steps; ++s) {
    if (rng.Uniform() < kSokobanChangeDirectionProb) dir = static_cast<int>(rng.Below(4));
    row = std::clamp(row + kWalkDirections[dir][0], 1, h_ - 2);
    col = std::clamp(col + kWalkDirections[dir][1], 1, w_ - 2);
    const auto& mask = kMasks[rng.Below(5)];
    for (int dr = 0; dr < 3; ++dr) {
      for (int dc = 0; dc < 3; ++dc) {
        if (mask[dr][dc]) room_[(row - 1 + dr) * w_ + (col - 1 + dc)] = kFloor;
      }
    }
  }
  // The outer border is always wall.
  for (int c = 0; c < w_; ++c) room_[c] = room_[(h_ - 1) * w_ + c] = kWall;
  for (int r = 0; r < h_; ++r) room_[r * w_] = room_[r * w_ + w_ - 1] = kWall;
}

bool SokobanGenerator::Placement(Rng& rng) {
  // Floor cells in row-major order; too few of them is a failure of the whole generation.
  auto collect_floor = [this] {
    floor_.clear();
    for (int i = 0; i < n_; ++i) {
      if (room_[i] == kFloor) floor_.push_back(i);
    }
  };
  collect_floor();
  if (static_cast<int>(floor_.size()) <= k_ + 1) return false;
  room_[floor_[rng.Below(floor_.size())]] = kPlayer;
  // Each target goes on a cell that is still plain floor (the list is recomputed every time).
  for (int b = 0; b < k_; ++b) {
    collect_floor();
    room_[floor_[rng.Below(floor_.size())]] = kTarget;
  }
  return true;
}

int SokobanGenerator::ReverseMove(int depth, int action) {
  const uint8_t* from = stack_states_.data() + static_cast<size_t>(depth) * n_;
  const int player = stack_player_[depth];
  const int offset = kActionDirections[action % 4][0] * w_ + kActionDirections[action % 4][1];
  const int next = player + offset;
  // The player moves only onto floor or an empty target; otherwise the child equals the parent.
  if (from[next] != kFloor && from[next] != kTarget) return 0;

  uint8_t* to = stack_states_.data() + static_cast<size_t>(depth + 1) * n_;
  std::memcpy(to, from, n_);
  std::copy_n(stack_mapping_.begin() + depth * k_, k_, stack_mapping_.begin() + (depth + 1) * k_);
  to[player] = fixed_[player];
  to[next] = kPlayer;
  stack_player_[depth + 1] = next;

  // A pull (actions 0-3) drags the box behind the old player cell into that cell.
  if (action < 4) {
    const int behind = player - offset;
    if (to[behind] == kBoxOnTarget || to[behind] == kBox) {
      to[player] = kBoxOnTarget;
      to[behind] = fixed_[behind];
      int* mapping = stack_mapping_.data() + (depth + 1) * k_;
      for (int j = 0; j < k_; ++j) {
        if (mapping[j] == behind) mapping[j] = player;
      }
      return 2;
    }
  }
  return 1;
}

void SokobanGenerator::Search(int depth, int64_t box_swaps, int ttl) {
  ttl -= 1;
  if (ttl <= 0 || explored_.size() >= kSokobanMaxExplored) return;
  const uint8_t* state = stack_states_.data() + static_cast<size_t>(depth) * n_;
  if (!explored_.Insert(state)) return;

  // Score on first visit: pulls on the path x total Manhattan displacement of the boxes from their
  // own targets; 0 unless every target is visible (no box on one, no player on one).
  int empty_targets = 0;
  for (int i = 0; i < n_; ++i) empty_targets += state[i] == kTarget;
  int64_t score = 0;
  if (empty_targets == k_) {
    int64_t displacement = 0;
    const int* mapping = stack_mapping_.data() + depth * k_;
    for (int j = 0; j < k_; ++j) {
      displacement += std::abs(mapping[j] / w_ - targets_[j] / w_) +
                      std::abs(mapping[j] % w_ - targets_[j] % w_);
    }
    score = box_swaps * displacement;
  }
  if (score > best_score_) {
    best_score_ = score;
    best_.assign(state, state + n_);
  }

  // Children in action order 0..7. The original passes the parent's last-pull marker down
  // unchanged, so every pull counts as a box swap. Children equal to their parent or already
  // explored would return at once, so they are skipped.
  for (int action = 0; action < 8; ++action) {
    const int moved = ReverseMove(depth, action);
    if (moved == 0) continue;
    if (explored_.Contains(stack_states_.data() + static_cast<size_t>(depth + 1) * n_)) continue;
    Search(depth + 1, box_swaps + (moved == 2 ? 1 : 0), ttl);
  }
}

int64_t SokobanGenerator::ReversePlay() {
  // The solved position: every target holds a box (code 4), the player where it was placed.
  fixed_ = room_;
  targets_.clear();
  int player = -1;
  for (int i = 0; i < n_; ++i) {
    if (fixed_[i] == kPlayer) {
      fixed_[i] = kFloor;
      player = i;
    } else if (fixed_[i] == kTarget) {
      targets_.push_back(i);
    }
  }
  stack_states_.resize(static_cast<size_t>(kSokobanSearchTtl + 1) * n_);
  stack_player_.resize(kSokobanSearchTtl + 1);
  stack_mapping_.resize(static_cast<size_t>(kSokobanSearchTtl + 1) * k_);
  for (int i = 0; i < n_; ++i) stack_states_[i] = room_[i] == kTarget ? kBox : room_[i];
  stack_player_[0] = player;
  std::copy(targets_.begin(), targets_.end(), stack_mapping_.begin());

  explored_.Clear(n_);
  best_score_ = -1;
  Search(0, 0, kSokobanSearchTtl);
  return best_score_;
}

SokobanRoom SokobanGenerator::Generate(int dim_h, int dim_w, int num_boxes, uint64_t room_seed,
                                       SokobanGenerationStats* stats) {
  if (dim_h < 3 || dim_w < 3 || num_boxes < 1 || (dim_h - 2) * (dim_w - 2) <= num_boxes + 1) {
    throw Error("GenerateRoom: cannot make a " + std::to_string(dim_h) + "x" +
                std::to_string(dim_w) + " room with " + std::to_string(num_boxes) + " boxes");
  }
  h_ = dim_h;
  w_ = dim_w;
  n_ = dim_h * dim_w;
  k_ = num_boxes;
  room_.assign(n_, kWall);
  SokobanGenerationStats local;
  SokobanGenerationStats& st = stats ? *stats : local;
  st = SokobanGenerationStats{};

  // gym-sokoban makes up to 4 tries and, when all fail (or a placement fails), starts the whole
  // generation again; drawing on from one stream, that is simply a loop until a room is accepted.
  Rng rng(room_seed);
  for (;;) {
    ++st.tries;
    Topology(rng);
    if (!Placement(rng)) {
      ++st.placement_failures;
      continue;
    }
    const int64_t score = ReversePlay();
    if (score <= 0) {
      ++st.zero_score_tries;
      continue;
    }
    st.explored_states = explored_.size();
    st.best_score = score;
    SokobanRoom room;
    room.height = h_;
    room.width = w_;
    room.num_boxes = k_;
    room.fixed = fixed_;
    room.state = best_;
    for (uint8_t& c : room.state) {
      if (c == kBoxOnTarget) c = kBox;
    }
    st.floor_cells = static_cast<int>(
        std::count_if(room.fixed.begin(), room.fixed.end(), [](uint8_t c) { return c != kWall; }));
    return room;
  }
}

SokobanRoom GenerateRoom(int dim_h, int dim_w, int num_boxes, uint64_t room_seed,
                         SokobanGenerationStats* stats) {
  thread_local SokobanGenerator generator;
  return generator.Generate(dim_h, dim_w, num_boxes, room_seed, stats);
}

}  // namespace seer
