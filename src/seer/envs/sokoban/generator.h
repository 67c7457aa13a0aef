// Sokoban room generation, a port of gym-sokoban's room_utils.generate_room.
//
// A room is made in three stages (docs/envs/sokoban.md, shared/reference/environments.md §4.5):
// a random walk stamps 3x3 masks to carve the floor (topology), the player and K targets are put
// on random floor cells (placement), and a depth-first search plays the game backwards from the
// solved position (boxes on their targets), pulling boxes away; the reached state that scores
// highest (pulls x total box displacement) becomes the start state. Every draw comes from one Rng
// seeded with the room seed, so a room seed always gives the same room.
#pragma once

#include <cstdint>
#include <vector>

#include "seer/core/rng.h"

namespace seer {

// Cell codes of gym-sokoban. `fixed` uses kWall, kFloor and kTarget; `state` uses all but
// kPlayerOnTarget, which exists only in rendering.
enum class SokobanCell : uint8_t {
  kWall = 0,
  kFloor = 1,
  kTarget = 2,  // empty target
  kBoxOnTarget = 3,
  kBox = 4,  // box off target
  kPlayer = 5,
  kPlayerOnTarget = 6,
};

inline constexpr uint8_t Code(SokobanCell c) { return static_cast<uint8_t>(c); }

struct SokobanRoom {
  int height = 0;
  int width = 0;
  int num_boxes = 0;
  std::vector<uint8_t> fixed;  // height * width, row-major: walls, floor, targets
  std::vector<uint8_t> state;  // height * width, row-major: fixed plus boxes and the player
};

// What one GenerateRoom call did (for tests and benchmarks).
struct SokobanGenerationStats {
  int tries = 0;                // topologies generated (placement failures included)
  int placement_failures = 0;   // topologies with too few floor cells
  int zero_score_tries = 0;     // searches whose best score was 0
  int64_t explored_states = 0;  // states visited by the accepted search
  int64_t best_score = 0;       // score of the accepted room
  int floor_cells = 0;          // non-wall cells of the accepted room
};

// Generation parameters of gym-sokoban.
inline constexpr double kSokobanChangeDirectionProb = 0.35;
inline constexpr int kSokobanTries = 4;
inline constexpr int kSokobanSearchTtl = 300;
inline constexpr int64_t kSokobanMaxExplored = 300000;

// Generates a dim_h x dim_w room with num_boxes boxes from room_seed. Retries (from the same
// stream) until a room is accepted. Throws seer::Error on impossible parameters.
SokobanRoom GenerateRoom(int dim_h, int dim_w, int num_boxes, uint64_t room_seed,
                         SokobanGenerationStats* stats = nullptr);

// The same, reusing scratch buffers between calls (one per env; not thread-safe).
class SokobanGenerator {
 public:
  SokobanRoom Generate(int dim_h, int dim_w, int num_boxes, uint64_t room_seed,
                       SokobanGenerationStats* stats = nullptr);

 private:
  // Open-addressing set of grids (n bytes each), stored in one arena; Clear() is O(1).
  class GridSet {
   public:
    void Clear(int cells);
    // Inserts grid; returns false when it was already present.
    bool Insert(const uint8_t* grid);
    bool Contains(const uint8_t* grid) const;
    int64_t size() const { return size_; }

   private:
    struct Slot {
      uint32_t stamp = 0;
      uint32_t index = 0;
      uint64_t hash = 0;
    };
    uint64_t Hash(const uint8_t* grid) const;
    // The slot holding grid, or the empty slot where it would go.
    size_t Find(const uint8_t* grid, uint64_t hash) const;
    void Grow();

    int cells_ = 0;
    int64_t size_ = 0;
    uint32_t stamp_ = 0;
    std::vector<Slot> slots_;
    std::vector<uint8_t> arena_;
  };

  void Topology(Rng& rng);
  bool Placement(Rng& rng);
  // Reverse play from the solved state; returns the best score and leaves best_ filled.
  int64_t ReversePlay();
  void Search(int depth, int64_t box_swaps, int ttl);
  // Applies reverse action `action` to level depth+1 (copied from depth); returns 0 when nothing
  // changed, 1 for a plain move, 2 when a box was pulled.
  int ReverseMove(int depth, int action);

  int h_ = 0, w_ = 0, n_ = 0, k_ = 0;
  std::vector<uint8_t> room_;   // topology + placement (player 5, targets 2)
  std::vector<uint8_t> fixed_;  // room_ with the player cell back to floor
  std::vector<int> floor_;      // scratch: floor cell indices
  std::vector<int> targets_;    // target cell of mapping entry j
  // Search stack: per depth a grid, the player cell and the box mapping (target j -> cell).
  std::vector<uint8_t> stack_states_;
  std::vector<int> stack_player_;
  std::vector<int> stack_mapping_;
  GridSet explored_;
  int64_t best_score_ = -1;
  std::vector<uint8_t> best_;
};

}  // namespace seer
