#include "seer/envs/sokoban/solver.h"

#include <algorithm>
#include <deque>
#include <unordered_map>

#include "seer/envs/sokoban/sokoban.h"

namespace seer {

namespace {
constexpr uint8_t kWall = Code(SokobanCell::kWall);
constexpr uint8_t kTarget = Code(SokobanCell::kTarget);
constexpr uint8_t kBoxOnTarget = Code(SokobanCell::kBoxOnTarget);
constexpr uint8_t kBox = Code(SokobanCell::kBox);
constexpr uint8_t kPlayer = Code(SokobanCell::kPlayer);
}  // namespace

std::optional<std::vector<int64_t>> SolveSokoban(const SokobanRoom& room, int max_steps) {
  const int w = room.width, n = room.height * room.width;
  struct Node {
    int player = -1;
    std::vector<int> boxes;  // sorted cells
  };
  auto key = [n](const Node& s) {
    uint64_t k = s.player;
    for (int b : s.boxes) k = k * n + b;
    return k;
  };
  Node start;
  std::vector<int> targets;
  for (int i = 0; i < n; ++i) {
    if (room.state[i] == kPlayer) start.player = i;
    if (room.state[i] == kBox || room.state[i] == kBoxOnTarget) start.boxes.push_back(i);
    if (room.fixed[i] == kTarget) targets.push_back(i);
  }
  // parent[key] = (parent key, action)
  std::unordered_map<uint64_t, std::pair<uint64_t, int>> parent;
  std::unordered_map<uint64_t, int> depth;
  std::deque<Node> queue = {start};
  depth[key(start)] = 0;
  const int offsets[4] = {-w, w, -1, 1};
  while (!queue.empty()) {
    Node s = queue.front();
    queue.pop_front();
    const uint64_t sk = key(s);
    if (s.boxes == targets) {
      std::vector<int64_t> actions;
      for (uint64_t k = sk; k != key(start); k = parent[k].first)
        actions.push_back(parent[k].second);
      std::reverse(actions.begin(), actions.end());
      return actions;
    }
    if (depth[sk] >= max_steps) continue;
    for (int a = 0; a < 4; ++a) {
      Node t = s;
      const int next = s.player + offsets[a];
      if (room.fixed[next] == kWall) continue;
      auto box = std::find(t.boxes.begin(), t.boxes.end(), next);
      if (box != t.boxes.end()) {
        const int beyond = next + offsets[a];
        if (room.fixed[beyond] == kWall ||
            std::find(t.boxes.begin(), t.boxes.end(), beyond) != t.boxes.end()) {
          continue;
        }
        *box = beyond;
        std::sort(t.boxes.begin(), t.boxes.end());
      }
      t.player = next;
      const uint64_t tk = key(t);
      if (depth.count(tk)) continue;
      depth[tk] = depth[sk] + 1;
      parent[tk] = {sk, a};
      queue.push_back(t);
    }
  }
  return std::nullopt;
}

}  // namespace seer
