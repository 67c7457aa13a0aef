#include "seer/envs/craft/blueprint.h"

#include <charconv>
#include <sstream>

#include "seer/core/error.h"

namespace seer {
namespace {

// Splits a line into whitespace-separated words, dropping a '#' comment.
std::vector<std::string_view> Words(std::string_view line) {
  if (const size_t hash = line.find('#'); hash != std::string_view::npos) {
    line = line.substr(0, hash);
  }
  std::vector<std::string_view> words;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    size_t j = i;
    while (j < line.size() && line[j] != ' ' && line[j] != '\t' && line[j] != '\r') ++j;
    if (j > i) words.push_back(line.substr(i, j - i));
    i = j;
  }
  return words;
}

}  // namespace

CraftBlueprint ParseCraftBlueprint(std::string_view name, std::string_view text) {
  CraftBlueprint bp;
  bp.name = std::string(name);
  bool have_area = false, have_blocks = false, have_slopes = false, have_goal = false;
  int line_no = 0;
  size_t start = 0;
  while (start <= text.size()) {
    size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view line = text.substr(start, end - start);
    start = end + 1;
    ++line_no;
    const auto words = Words(line);
    if (words.empty()) continue;
    const std::string where = "blueprint " + bp.name + " line " + std::to_string(line_no) + ": ";

    // The numbers after the keyword (and after the design kind).
    const size_t first = words[0] == "design" ? 2 : 1;
    if (words[0] == "design" && words.size() < 2) throw Error(where + "'design' needs a kind");
    std::vector<int> v;
    for (size_t i = first; i < words.size(); ++i) {
      int n = 0;
      const auto [p, ec] = std::from_chars(words[i].data(), words[i].data() + words[i].size(), n);
      if (ec != std::errc() || p != words[i].data() + words[i].size()) {
        throw Error(where + "'" + std::string(words[i]) + "' is not an integer");
      }
      v.push_back(n);
    }
    auto expect = [&](size_t n, const char* what) {
      if (v.size() != n) {
        throw Error(where + "'" + std::string(words[0]) + "' takes " + std::to_string(n) +
                    " numbers (" + what + "), got " + std::to_string(v.size()));
      }
    };
    // Objects must lie inside the area, or on the wall row/column that negative indices reach
    // (CraftEnv's check: x < length, y < width, z <= height).
    auto point = [&](int i) {
      if (!have_area) throw Error(where + "'area' must come first");
      const CraftPoint p{v[i], v[i + 1], v[i + 2]};
      if (p.x >= bp.length || p.y >= bp.width || p.z > bp.height || p.x < -1 - bp.length ||
          p.y < -1 - bp.width || p.z < 0) {
        throw Error(where + "(" + std::to_string(p.x) + ", " + std::to_string(p.y) + ", " +
                    std::to_string(p.z) + ") is outside the " + std::to_string(bp.length) + "x" +
                    std::to_string(bp.width) + "x" + std::to_string(bp.height) + " area");
      }
      return p;
    };
    auto yaw = [&](int y) {
      if (y < 0 || y > 3) throw Error(where + "yaw " + std::to_string(y) + " is not in 0..3");
      return y;
    };
    auto inside = [&](const CraftPoint& p, const char* what) {
      if (p.x < 0 || p.y < 0 || p.z < 1) {
        throw Error(where + "a " + std::string(what) +
                    " must be inside the area (x, y >= 0, z >= 1)");
      }
    };

    const std::string_view key = words[0];
    if (key == "area") {
      expect(3, "length width height");
      if (v[0] < 1 || v[1] < 1 || v[2] < 1 || v[0] > 16 || v[1] > 16 || v[2] > 8) {
        throw Error(where + "area sizes must be in 1..16 x 1..16 x 1..8");
      }
      bp.length = v[0], bp.width = v[1], bp.height = v[2];
      have_area = true;
    } else if (key == "block_num" || key == "slope_num") {
      expect(1, "a count");
      if (v[0] < 0 || v[0] > 64) throw Error(where + "count must be in 0..64");
      (key == "block_num" ? bp.block_num : bp.slope_num) = v[0];
      (key == "block_num" ? have_blocks : have_slopes) = true;
    } else if (key == "block") {
      expect(3, "x y z");
      bp.blocks.push_back(point(0));
      inside(bp.blocks.back(), "block");
    } else if (key == "fold_slope") {
      expect(4, "x y z yaw");
      bp.folded_slopes.push_back({point(0), yaw(v[3])});
      inside(bp.folded_slopes.back().at, "slope");
    } else if (key == "smartcar") {
      expect(4, "x y z yaw");
      bp.smartcars.push_back({point(0), yaw(v[3])});
      inside(bp.smartcars.back().at, "smartcar");
    } else if (key == "flag") {
      expect(3, "x y z");
      bp.flags.push_back(point(0));
    } else if (key == "goal") {
      expect(3, "x y z");
      bp.goal = point(0);
      have_goal = true;
    } else if (key == "design") {
      const std::string_view kind = words[1];
      CraftDesignKind k;
      if (kind == "block") k = CraftDesignKind::kBlock;
      else if (kind == "folded_slope") k = CraftDesignKind::kFoldedSlope;
      else if (kind == "unfolded_body") k = CraftDesignKind::kUnfoldedBody;
      else if (kind == "unfolded_foot") k = CraftDesignKind::kUnfoldedFoot;
      else {
        throw Error(where + "unknown design kind '" + std::string(kind) +
                    "' (expected block, folded_slope, unfolded_body, unfolded_foot)");
      }
      expect(3, "x y z");
      bp.design.push_back({k, point(0)});
      inside(bp.design.back().at, "design target");
    } else {
      throw Error(where + "unknown keyword '" + std::string(key) +
                  "' (expected area, block_num, slope_num, block, fold_slope, smartcar, flag, "
                  "goal, design)");
    }
  }

  const std::string where = "blueprint " + bp.name + ": ";
  if (!have_area || !have_blocks || !have_slopes || !have_goal) {
    throw Error(where + "needs 'area', 'block_num', 'slope_num' and 'goal'");
  }
  if (static_cast<int>(bp.blocks.size()) != bp.block_num ||
      static_cast<int>(bp.folded_slopes.size()) != bp.slope_num) {
    throw Error(where + "places " + std::to_string(bp.blocks.size()) + " blocks and " +
                std::to_string(bp.folded_slopes.size()) + " slopes but declares block_num " +
                std::to_string(bp.block_num) + " and slope_num " + std::to_string(bp.slope_num) +
                " (random placement of the rest is not supported)");
  }
  if (bp.smartcars.empty() || bp.smartcars.size() > 8) throw Error(where + "needs 1..8 smartcars");
  if (bp.design.empty()) throw Error(where + "has no design targets");
  return bp;
}

CraftBlueprint LoadCraftBlueprint(std::string_view name) {
  std::string names;
  for (const EmbeddedBlueprint& b : EmbeddedCraftBlueprints()) {
    if (b.name == name) return ParseCraftBlueprint(b.name, b.text);
    names += (names.empty() ? "" : ", ") + std::string(b.name);
  }
  throw Error("no embedded CraftEnv blueprint '" + std::string(name) + "' (have: " + names + ")");
}

}  // namespace seer
