// Breadth-first Sokoban solver: shortest action sequences for small rooms (tests, data for
// preference-learning tests, `seer env` tools).
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "seer/envs/sokoban/generator.h"

namespace seer {

// Breadth-first search over (player, box set) with the four push actions (a push without a box
// is a move, and a move action is never better than the push in the same direction). Returns
// the shortest solution (SEER actions) of at most max_steps, or nullopt.
std::optional<std::vector<int64_t>> SolveSokoban(const SokobanRoom& room, int max_steps);

}  // namespace seer
