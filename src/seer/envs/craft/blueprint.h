// CraftEnv blueprints: the initial scene and the design (goal) of a building task, as data.
//
// The files live in envs/craft/blueprints/ and are compiled into the library at build time
// (embed_blueprints.cmake), so programs need no data files. Facts from CraftEnv's blueprint YAMLs
// (../shared/reference/environments.md §5.4); the line format is documented in
// docs/envs/craftenv.md.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace seer {

struct EmbeddedBlueprint {
  std::string_view name;  // file name, e.g. "strip_shaped.txt"
  std::string_view text;
};

// Every file of blueprints/ (the definition is generated at build time).
std::span<const EmbeddedBlueprint> EmbeddedCraftBlueprints();

// What a design target asks for at its cell (GoalEnv's key_mapping).
enum class CraftDesignKind { kBlock, kFoldedSlope, kUnfoldedBody, kUnfoldedFoot };

struct CraftPoint {
  int x = 0, y = 0, z = 0;
  bool operator==(const CraftPoint&) const = default;
};

struct CraftBlueprint {
  std::string name;               // file name, for messages
  int length = 0, width = 0, height = 0;  // area (x, y, z)
  int block_num = 0;              // observation rows of blocks
  int slope_num = 0;              // observation rows per slope kind
  std::vector<CraftPoint> blocks;
  struct Slope {
    CraftPoint at;
    int yaw = 0;
  };
  std::vector<Slope> folded_slopes;
  struct Car {
    CraftPoint at;
    int yaw = 0;
  };
  std::vector<Car> smartcars;     // in car-id order
  std::vector<CraftPoint> flags;
  CraftPoint goal;                // the "goal" object (its row in the observation)
  struct Target {
    CraftDesignKind kind;
    CraftPoint at;
  };
  std::vector<Target> design;     // in file order
};

// Parses blueprint text; throws seer::Error naming `name` and the line on bad input.
CraftBlueprint ParseCraftBlueprint(std::string_view name, std::string_view text);
// The embedded blueprint file `name` (e.g. "strip_shaped.txt"), parsed.
CraftBlueprint LoadCraftBlueprint(std::string_view name);

}  // namespace seer
