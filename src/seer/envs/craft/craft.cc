#include "seer/envs/craft/craft.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <unordered_map>

#include "seer/core/bytes.h"
#include "seer/core/error.h"

namespace seer {
namespace {

using A = CraftAction;
using O = CraftObject;

constexpr int kObDim = 13;  // CraftEnv's per-object vector
// Direction d = 0..3 is +x, +y, -x, -y (CraftEnv's yaw_to_dir).
constexpr int kDir[4][2] = {{1, 0}, {0, 1}, {-1, 0}, {0, -1}};

int Mod4(int v) { return ((v % 4) + 4) % 4; }

// The world offset of a move action (ACTION_ARG), {0, 0} for the others.
std::array<int, 2> MoveArg(A a) {
  switch (a) {
    case A::kMoveForward:
      return {0, 1};
    case A::kMoveBack:
      return {0, -1};
    case A::kMoveLeft:
      return {-1, 0};
    case A::kMoveRight:
      return {1, 0};
    case A::kMoveForwardLeft:
      return {-1, 1};
    case A::kMoveForwardRight:
      return {1, 1};
    case A::kMoveBackLeft:
      return {-1, -1};
    case A::kMoveBackRight:
      return {1, -1};
    default:
      return {0, 0};
  }
}
// The moves the action helper plans (utils.is_move_action: 6..9; the diagonals are not).
bool IsHelperMove(A a) { return a >= A::kMoveForward && a <= A::kMoveRight; }

bool CanLift(O t) { return t == O::kBlock || t == O::kFlag || t == O::kFoldedSlope; }
bool CanStand(O t) { return t == O::kGround || t == O::kBlock; }
bool AirOrGear(O t) { return t == O::kAir || t == O::kFoldedSlopeGear; }

CraftCell Make(O type, int yaw = 0) {
  CraftCell c;
  c.type = type;
  c.yaw = static_cast<int8_t>(yaw);
  return c;
}

// A cell read beyond the high end of the grid: Python would raise; it acts as a wall here (no
// car reaches a level where this happens in the three tasks).
const CraftCell kOutside = Make(O::kWall);

std::string Pos(int x, int y, int z) {
  return "(" + std::to_string(x) + ", " + std::to_string(y) + ", " + std::to_string(z) + ")";
}

// Smartcar.move_action's bookkeeping of slopes (0 free, 1 on a foot, 2 on a body), after a move
// onto a cell of type `here` above one of type `below`: a foot here from 0 gives 1; a body here
// from 1 gives 2, one level up; a body below from 0 gives 2; a foot below from 2 gives 1, one
// level down; anything else gives 0.
void SlopeAfterMove(O here, O below, int& z, int& moving_over_slope) {
  if (here == O::kUnfoldedSlopeFoot && moving_over_slope == 0) {
    moving_over_slope = 1;
  } else if (here == O::kUnfoldedSlopeBody && moving_over_slope == 1) {
    moving_over_slope = 2;
    z += 1;
  } else if (below == O::kUnfoldedSlopeBody && moving_over_slope == 0) {
    moving_over_slope = 2;
  } else if (below == O::kUnfoldedSlopeFoot && moving_over_slope == 2) {
    moving_over_slope = 1;
    z -= 1;
  } else {
    moving_over_slope = 0;
  }
}

}  // namespace

// ---- Tasks ----------------------------------------------------------------------------------

const std::vector<CraftTask>& CraftTasks() {
  static const std::vector<CraftTask> tasks = [] {
    struct Base {
      const char* name;
      const char* what;
      const char* file;
    };
    const Base bases[] = {
        {"craft-strip", "strip-shaped building (4-block wall), max return 12", "strip_shaped.txt"},
        {"craft-block", "block-shaped building (2x2 square), max return 12", "block_shaped.txt"},
        {"craft-two-story", "simple two-story building (slope + stacked blocks), max return 13",
         "simple_two_story.txt"},
    };
    struct Variant {
      const char* suffix;
      const char* what;
      CraftOptions options;
    };
    const Variant variants[] = {
        {"", "2 cars, joint 225 actions, whole A* plan per step", {}},
        {"-continue",
         "2 cars, joint 225 actions, CraftEnv's plan continuation",
         {.plan = CraftPlan::kContinue}},
        {"-alternate",
         "2 cars driven in turns, 15 actions, whole plan per step",
         {.control = CraftControl::kAlternate}},
        {"-single",
         "first car only, 15 actions, whole plan per step",
         {.control = CraftControl::kSingle}},
        {"-short",
         "2 cars, joint 225 actions, whole A* plan per step, CraftEnv's shipped max_steps 18",
         {.max_steps = 18}},
    };
    std::vector<CraftTask> t;
    for (const Variant& v : variants) {
      for (const Base& b : bases) {
        CraftTask task{std::string(b.name) + v.suffix, "", b.file, v.options};
        task.description = std::string("CraftEnv ") + b.what + "; " + v.what + ", " +
                           std::to_string(v.options.max_steps + 2) + " steps";
        t.push_back(task);
      }
    }
    return t;
  }();
  return tasks;
}

// ---- Construction ---------------------------------------------------------------------------

namespace {

// The task's blueprint, with the cars the control option keeps.
CraftBlueprint BlueprintFor(const CraftTask& task) {
  CraftBlueprint bp = LoadCraftBlueprint(task.blueprint);
  const CraftOptions& o = task.options;
  SEER_CHECK(o.max_steps >= 0 && o.search_depth >= 0) << "bad CraftEnv options for " << task.name;
  if (o.control == CraftControl::kSingle) bp.smartcars.resize(1);
  if (o.control == CraftControl::kAlternate && bp.smartcars.size() < 2) {
    throw Error(task.name + ": alternating control needs at least two cars");
  }
  if (o.control == CraftControl::kJoint && bp.smartcars.size() > 2) {
    throw Error(task.name + ": joint control supports at most two cars");
  }
  return bp;
}

// Rows: own car, all cars, S folded slopes, S bodies, S feet, B blocks, flag, goal.
int ObservationRows(const CraftBlueprint& bp) {
  return 1 + static_cast<int>(bp.smartcars.size()) + 3 * bp.slope_num + bp.block_num + 2;
}

EnvSpec SpecFor(const CraftTask& task, const CraftBlueprint& bp) {
  const float lo = -static_cast<float>(std::max(bp.length, bp.width) + 1);
  const float hi = static_cast<float>(std::max({bp.length, bp.width, bp.height + 1}));
  const int cars = static_cast<int>(bp.smartcars.size());
  int64_t actions = kCraftNumActions;
  if (task.options.control == CraftControl::kJoint && cars == 2) {
    actions = kCraftNumActions * kCraftNumActions;
  }
  return EnvSpec{task.name, Box(lo, hi, {static_cast<int64_t>(ObservationRows(bp)) * kObDim}),
                 Discrete(actions), task.options.max_steps + 2};
}

}  // namespace

CraftEnv::CraftEnv(CraftTask task)
    : task_(std::move(task)), blueprint_(BlueprintFor(task_)), spec_(SpecFor(task_, blueprint_)) {
  nx_ = blueprint_.length + 1;
  ny_ = blueprint_.width + 1;
  nz_ = blueprint_.height + 1;
  obs_.assign(static_cast<size_t>(ObservationRows(blueprint_)) * kObDim, 0.0f);
}

int CraftEnv::cars_per_action() const {
  return task_.options.control == CraftControl::kJoint
             ? static_cast<int>(blueprint_.smartcars.size())
             : 1;
}

int64_t CraftEnv::EncodeAction(std::span<const CraftAction> per_car) const {
  SEER_CHECK(static_cast<int>(per_car.size()) == cars_per_action())
      << task_.name << " takes " << cars_per_action() << " car actions per step";
  int64_t a = 0;
  for (CraftAction c : per_car) a = a * kCraftNumActions + static_cast<int64_t>(c);
  return a;
}

// ---- Grid -----------------------------------------------------------------------------------

const CraftCell& CraftEnv::cell(int x, int y, int z) const {
  // Python's indexing: -n..-1 wrap to the end, beyond the end reads as a wall (see kOutside).
  if (x < 0) x += nx_;
  if (y < 0) y += ny_;
  if (z < 0) z += nz_;
  if (x < 0 || y < 0 || z < 0 || x >= nx_ || y >= ny_ || z >= nz_) return kOutside;
  return grid_[(static_cast<size_t>(x) * ny_ + y) * nz_ + z];
}

CraftCell& CraftEnv::At(int x, int y, int z) {
  if (x < 0) x += nx_;
  if (y < 0) y += ny_;
  if (z < 0) z += nz_;
  SEER_CHECK(x >= 0 && y >= 0 && z >= 0 && x < nx_ && y < ny_ && z < nz_)
      << task_.name << ": write outside the grid at " << Pos(x, y, z);
  return grid_[(static_cast<size_t>(x) * ny_ + y) * nz_ + z];
}

void CraftEnv::BuildScene() {
  // Blackboard.reset: air everywhere, ground at z = 0, walls on the high row and column.
  grid_.assign(static_cast<size_t>(nx_) * ny_ * nz_, CraftCell{});
  for (int x = 0; x < nx_; ++x) {
    for (int y = 0; y < ny_; ++y) At(x, y, 0) = Make(O::kGround);
  }
  for (int z = 0; z < nz_; ++z) {
    for (int y = 0; y < ny_; ++y) At(-1, y, z) = Make(O::kWall);
    for (int x = 0; x < nx_; ++x) At(x, -1, z) = Make(O::kWall);
  }
  // Scene.reset: blocks (by level), folded slopes with their gears, flags; each marks the cell
  // below as carrying something.
  std::vector<CraftPoint> blocks = blueprint_.blocks;
  std::stable_sort(blocks.begin(), blocks.end(),
                   [](const CraftPoint& a, const CraftPoint& b) { return a.z < b.z; });
  for (const CraftPoint& p : blocks) {
    At(p.x, p.y, p.z) = Make(O::kBlock);
    At(p.x, p.y, p.z - 1).obj_on_it = -2;
  }
  auto slopes = blueprint_.folded_slopes;
  std::stable_sort(slopes.begin(), slopes.end(),
                   [](const auto& a, const auto& b) { return a.at.z < b.at.z; });
  for (const auto& s : slopes) {
    At(s.at.x, s.at.y, s.at.z) = Make(O::kFoldedSlope, s.yaw);
    At(s.at.x, s.at.y, s.at.z - 1).obj_on_it = -2;
    At(s.at.x + kDir[s.yaw][0], s.at.y + kDir[s.yaw][1], s.at.z) = Make(O::kFoldedSlopeGear, s.yaw);
  }
  for (const CraftPoint& p : blueprint_.flags) {
    At(p.x, p.y, p.z) = Make(O::kFlag);
    At(p.x, p.y, p.z - 1).obj_on_it = -2;
  }
  // Smartcar.reset, in id order.
  cars_.clear();
  for (size_t i = 0; i < blueprint_.smartcars.size(); ++i) {
    const auto& s = blueprint_.smartcars[i];
    CraftCar car;
    car.x = s.at.x, car.y = s.at.y, car.z = s.at.z, car.yaw = s.yaw;
    cars_.push_back(car);
    At(car.x, car.y, car.z - 1).obj_on_it = static_cast<int8_t>(i);
  }
}

// ---- Masks (action_mask.py) -----------------------------------------------------------------

struct CraftEnv::Pose {
  int x, y, z, yaw;
  bool is_lift;
  CraftCell lift_obj;
  int moving_over_slope;
};

CraftEnv::Pose CraftEnv::PoseOf(int id) const {
  const CraftCar& c = cars_[id];
  return Pose{c.x, c.y, c.z, c.yaw, c.is_lift, c.lift_obj, c.moving_over_slope};
}

bool CraftEnv::MoveMask(const Pose& p, int id, int dx, int dy) const {
  // Diagonal moves are never allowed.
  if (dx != 0 && dy != 0) return false;
  const CraftCell& obj = cell(p.x, p.y, p.z);
  const int nx = p.x + dx, ny = p.y + dy, z = p.z;
  const CraftCell& next = cell(nx, ny, z);
  const CraftCell& next_below = cell(nx, ny, z - 1);
  const bool forward = p.x + kDir[p.yaw][0] == nx && p.y + kDir[p.yaw][1] == ny;

  // State: on a slope only forward, which may finish the climb or the descent at once.
  if (p.moving_over_slope == 1) {
    if (!forward) return false;
    if (next.type == O::kUnfoldedSlopeBody) return true;
  }
  if (p.moving_over_slope == 2) {
    if (!forward) return false;
    if (next_below.type == O::kUnfoldedSlopeFoot) return true;
  }
  // Under a slope only forward; under a block or flag only forward or back.
  if (obj.type == O::kFoldedSlope || obj.type == O::kUnfoldedSlopeBody) {
    if (!forward) return false;
  }
  const int back_yaw = Mod4(p.yaw + 2);
  const bool backward = p.x + kDir[back_yaw][0] == nx && p.y + kDir[back_yaw][1] == ny;
  if (obj.type == O::kBlock || obj.type == O::kFlag) {
    if (!(forward || backward)) return false;
  }

  // Transition: something to stand on, no other car there.
  if (!CanStand(next_below.type) && next_below.type != O::kUnfoldedSlopeBody) return false;
  for (int i = 0; i < num_cars(); ++i) {
    if (i == id) continue;
    if (cars_[i].x == nx && cars_[i].y == ny && cars_[i].z == z) return false;
  }
  // A carried object or gear must not hit carried gears, the grid or other carried objects.
  if (p.is_lift && p.moving_over_slope == 0) {
    for (int i = 0; i < num_cars(); ++i) {
      const CraftCar& c = cars_[i];
      if (i == id || !c.is_lift || c.lift_obj.type != O::kFoldedSlope) continue;
      const int gy = c.lift_obj.yaw;
      if (c.x + kDir[gy][0] == nx && c.y + kDir[gy][1] == ny && c.z == z) return false;
    }
    if (p.lift_obj.type == O::kFoldedSlope) {
      const int gx = p.x + kDir[back_yaw][0] + dx, gy = p.y + kDir[back_yaw][1] + dy;
      const CraftCell& g = cell(gx, gy, z);
      if (g.type == O::kFoldedSlopeGear) {
        if (std::abs(g.yaw - p.lift_obj.yaw) != 2) return false;
      } else if (g.type != O::kAir) {
        return false;
      }
      for (int i = 0; i < num_cars(); ++i) {
        const CraftCar& c = cars_[i];
        if (i == id || !c.is_lift) continue;
        if (c.x == gx && c.y == gy && c.z == z) return false;
        if (c.lift_obj.type == O::kFoldedSlope) {
          const int cy = c.lift_obj.yaw;
          if (c.x + kDir[cy][0] == gx && c.y + kDir[cy][1] == gy && c.z == z &&
              std::abs(cy - p.lift_obj.yaw) != 2) {
            return false;
          }
        }
      }
    }
  }

  switch (next.type) {
    case O::kAir: {
      if (next_below.type != O::kUnfoldedSlopeBody) return true;
      // Down onto a slope: from free air or a block, heading down the slope, with room ahead.
      if (obj.type != O::kAir && obj.type != O::kBlock && obj.type != O::kFlag) return false;
      if (!(p.yaw == next_below.yaw && forward)) return false;
      if (next_below.obj_on_it != -1) return false;
      const int x2 = nx + kDir[p.yaw][0], y2 = ny + kDir[p.yaw][1];
      if (cell(x2, y2, z - 2).obj_on_it >= 0) return false;
      const CraftCell& below3 = cell(x2 + kDir[p.yaw][0], y2 + kDir[p.yaw][1], z - 2);
      return below3.obj_on_it == -1 && CanStand(below3.type);
    }
    case O::kBlock:
    case O::kFlag:
      // Drive in underneath, lengthwise.
      return !p.is_lift && (forward || backward);
    case O::kFoldedSlope:
    case O::kUnfoldedSlopeBody:
      // Reverse in from the side opposite the gear or foot.
      return !p.is_lift && p.yaw == Mod4(next.yaw + 2) && backward;
    case O::kFoldedSlopeGear:
      return !p.is_lift;
    case O::kUnfoldedSlopeFoot: {
      // Start climbing: from free air, facing the body, with a free body and a standing place
      // (with air, or a block or flag when not carrying, above it) beyond.
      if (obj.type != O::kAir) return false;
      if (!(p.yaw == Mod4(next.yaw + 2) && forward)) return false;
      if (cell(nx, ny, z - 1).obj_on_it >= 0) return false;
      const int x2 = nx + kDir[p.yaw][0], y2 = ny + kDir[p.yaw][1];
      if (cell(x2, y2, z).obj_on_it != -1) return false;
      const int x3 = x2 + kDir[p.yaw][0], y3 = y2 + kDir[p.yaw][1];
      const CraftCell& beyond = cell(x3, y3, z);
      const CraftCell& above = cell(x3, y3, z + 1);
      return CanStand(beyond.type) && beyond.obj_on_it < 0 &&
             (above.type == O::kAir ||
              ((above.type == O::kBlock || above.type == O::kFlag) && !p.is_lift));
    }
    default:
      return false;
  }
}

bool CraftEnv::RotateMask(const Pose& p, int id, int dir) const {
  if (p.moving_over_slope != 0) return false;
  const CraftCell& obj = cell(p.x, p.y, p.z);
  // Empty-handed: anywhere but inside a slope.
  if (!p.is_lift) return obj.type != O::kFoldedSlope && obj.type != O::kUnfoldedSlopeBody;

  // Carrying: no gear on the grid facing the wrong way beside the car...
  for (int d = 0; d < 4; ++d) {
    const CraftCell& n = cell(p.x + kDir[d][0], p.y + kDir[d][1], p.z);
    if (n.type == O::kFoldedSlopeGear && std::abs(n.yaw - d) != 2) return false;
  }
  // ...no other carried object or carried gear beside it...
  for (int i = 0; i < num_cars(); ++i) {
    const CraftCar& c = cars_[i];
    if (i == id || !c.is_lift) continue;
    for (int d = 0; d < 4; ++d) {
      if (c.x == p.x + kDir[d][0] && c.y == p.y + kDir[d][1] && c.z == p.z) return false;
    }
  }
  for (int i = 0; i < num_cars(); ++i) {
    const CraftCar& c = cars_[i];
    if (i == id || !c.is_lift || c.lift_obj.type != O::kFoldedSlope) continue;
    const int cy = c.lift_obj.yaw;
    for (int d = 0; d < 4; ++d) {
      if (c.x + kDir[cy][0] == p.x + kDir[d][0] && c.y + kDir[cy][1] == p.y + kDir[d][1] &&
          c.z == p.z && std::abs(cy - d) != 2) {
        return false;
      }
    }
  }
  // ...and a carried gear sweeps the diagonal cell between its old and new direction.
  if (p.lift_obj.type == O::kFoldedSlope) {
    const int g = p.lift_obj.yaw, ng = Mod4(g + dir);
    int dx, dy;
    if (g + ng == 1) {
      dx = 1, dy = 1;
    } else if (g + ng == 5) {
      dx = -1, dy = -1;
    } else if (g + ng == 3 && g * ng == 0) {
      dx = 1, dy = -1;
    } else {
      dx = -1, dy = 1;
    }
    const int ax = p.x + dx, ay = p.y + dy;
    if (!AirOrGear(cell(ax, ay, p.z).type)) return false;
    for (int i = 0; i < num_cars(); ++i) {
      const CraftCar& c = cars_[i];
      if (i != id && c.is_lift && c.x == ax && c.y == ay && c.z == p.z) return false;
    }
  }
  for (int d = 0; d < 4; ++d) {
    if (!AirOrGear(cell(p.x + kDir[d][0], p.y + kDir[d][1], p.z).type)) return false;
  }
  return true;
}

bool CraftEnv::Valid(const Pose& p, int id, CraftAction a) const {
  const CraftCell& obj = cell(p.x, p.y, p.z);
  const bool on_slope = p.moving_over_slope != 0;
  switch (a) {
    case A::kLift:
      return !on_slope && CanLift(obj.type) && !p.is_lift && obj.obj_on_it == -1;
    case A::kDrop:
      return !on_slope && p.is_lift;
    case A::kFold: {
      if (on_slope || obj.type != O::kUnfoldedSlopeBody || obj.obj_on_it != -1) return false;
      // No car standing at the foot.
      return cell(p.x + kDir[obj.yaw][0], p.y + kDir[obj.yaw][1], p.z - 1).obj_on_it < 0;
    }
    case A::kUnfold: {
      if (on_slope || p.is_lift || obj.type != O::kFoldedSlope) return false;
      const int nx = p.x + kDir[obj.yaw][0], ny = p.y + kDir[obj.yaw][1];
      const CraftCell& next_below = cell(nx, ny, p.z - 1);
      return AirOrGear(cell(nx, ny, p.z).type) && CanStand(next_below.type) &&
             !next_below.near_unfold_slope_body && !cell(p.x, p.y, p.z - 1).near_unfold_slope_body;
    }
    case A::kRotateLeft:
      return RotateMask(p, id, 1);
    case A::kRotateRight:
      return RotateMask(p, id, -1);
    case A::kStop:
      return !on_slope;
    default: {
      const auto d = MoveArg(a);
      return MoveMask(p, id, d[0], d[1]);
    }
  }
}

bool CraftEnv::PrimitiveValid(int id, CraftAction a) const {
  SEER_CHECK(id >= 0 && id < num_cars()) << "no car " << id;
  return Valid(PoseOf(id), id, a);
}

// ---- The action helper (planner/a_star.py) --------------------------------------------------

namespace {

struct Node {
  int x, y, z, yaw;
  bool is_lift;
  CraftCell lift_obj;
  int moving_over_slope;
  int parent = -1;
  double cost = 0.0, d_cost = 0.0;
  int depth = 0;
};

// A binary min-heap of node indices ordered by cost, with Python heapq's exact algorithms (so
// equal-cost plans are chosen as CraftEnv chooses them).
class Heap {
 public:
  explicit Heap(const std::vector<Node>& nodes) : nodes_(nodes) {}
  bool empty() const { return h_.empty(); }
  void Push(int n) {
    h_.push_back(n);
    SiftDown(0, static_cast<int>(h_.size()) - 1);
  }
  int Pop() {
    const int last = h_.back();
    h_.pop_back();
    if (h_.empty()) return last;
    const int top = h_[0];
    h_[0] = last;
    SiftUp(0);
    return top;
  }
  void Heapify() {
    for (int i = static_cast<int>(h_.size()) / 2 - 1; i >= 0; --i) SiftUp(i);
  }

 private:
  bool Less(int a, int b) const { return nodes_[a].cost < nodes_[b].cost; }
  void SiftDown(int start, int pos) {
    const int item = h_[pos];
    while (pos > start) {
      const int parent = (pos - 1) >> 1;
      if (!Less(item, h_[parent])) break;
      h_[pos] = h_[parent];
      pos = parent;
    }
    h_[pos] = item;
  }
  void SiftUp(int pos) {
    const int end = static_cast<int>(h_.size()), start = pos, item = h_[pos];
    int child = 2 * pos + 1;
    while (child < end) {
      const int right = child + 1;
      if (right < end && !Less(h_[child], h_[right])) child = right;
      h_[pos] = h_[child];
      pos = child;
      child = 2 * pos + 1;
    }
    h_[pos] = item;
    SiftDown(start, pos);
  }

  const std::vector<Node>& nodes_;
  std::vector<int> h_;
};

}  // namespace

std::array<int, 3> CraftEnv::GoalOf(int id, CraftAction a) const {
  // Smartcar.goal_from_action: the neighbour, one level up or down when the move climbs off the
  // foot onto the body or leaves the body for the foot.
  const CraftCar& c = cars_[id];
  const auto d = MoveArg(a);
  const int gx = c.x + d[0], gy = c.y + d[1];
  int gz = c.z;
  if (c.moving_over_slope != 0) {
    if (cell(gx, gy, c.z).type == O::kUnfoldedSlopeBody && c.moving_over_slope == 1) {
      gz = c.z + 1;
    } else if (cell(gx, gy, c.z - 1).type == O::kUnfoldedSlopeFoot && c.moving_over_slope == 2) {
      gz = c.z - 1;
    }
  }
  return {gx, gy, gz};
}

std::vector<CraftAction> CraftEnv::PlanTo(int id, int gx, int gy, int gz) const {
  const CraftCar& c = cars_[id];
  std::vector<Node> nodes;
  nodes.push_back(Node{c.x, c.y, c.z, c.yaw, c.is_lift, c.lift_obj, c.moving_over_slope});
  Heap open(nodes);
  // A node's key is its pose (x, y, z, yaw), as CraftEnv's.
  auto key_of = [&](const Node& n) { return ((n.x * ny_ + n.y) * nz_ + n.z) * 4 + n.yaw; };
  std::unordered_map<int, int> open_at;  // key -> node index in the open list
  std::vector<bool> closed(static_cast<size_t>(nx_) * ny_ * nz_ * 4, false);
  open.Push(0);
  open_at[key_of(nodes[0])] = 0;
  int goal = -1;
  const int depth_limit = task_.options.search_depth;
  constexpr int kMoves[4][2] = {{0, 1}, {0, -1}, {1, 0}, {-1, 0}};
  while (!open.empty()) {
    const int cur = open.Pop();
    open_at.erase(key_of(nodes[cur]));
    if (nodes[cur].x == gx && nodes[cur].y == gy && nodes[cur].z == gz) {
      goal = cur;
      break;
    }
    if (nodes[cur].depth > depth_limit) break;
    closed[key_of(nodes[cur])] = true;

    // Successors: the four moves, then rotations right and left, each if its mask allows.
    std::vector<Node> next;
    const Node n = nodes[cur];
    const Pose pose{n.x, n.y, n.z, n.yaw, n.is_lift, n.lift_obj, n.moving_over_slope};
    for (const auto& m : kMoves) {
      const int mx = n.x + m[0], my = n.y + m[1];
      if (mx < 0 || mx >= nx_ || my < 0 || my >= ny_) continue;
      if (!MoveMask(pose, id, m[0], m[1])) continue;
      Node s = n;
      s.x = mx, s.y = my;
      SlopeAfterMove(cell(s.x, s.y, s.z).type, cell(s.x, s.y, s.z - 1).type, s.z,
                     s.moving_over_slope);
      next.push_back(s);
    }
    for (int dir : {-1, 1}) {
      if (!RotateMask(pose, id, dir)) continue;
      Node s = n;
      s.yaw = Mod4(s.yaw + dir);
      if (s.is_lift && s.lift_obj.type == O::kFoldedSlope) {
        s.lift_obj.yaw = static_cast<int8_t>(Mod4(s.lift_obj.yaw + dir));
      }
      next.push_back(s);
    }
    for (Node s : next) {
      s.depth = n.depth + 1;
      s.d_cost = n.d_cost + 1.0;
      s.cost = s.d_cost + std::abs(s.x - gx) + std::abs(s.y - gy);
      s.parent = cur;
      const int key = key_of(s);
      if (closed[key]) continue;
      if (const auto it = open_at.find(key); it == open_at.end()) {
        nodes.push_back(s);
        const int idx = static_cast<int>(nodes.size()) - 1;
        open_at[key] = idx;
        open.Push(idx);
      } else if (nodes[it->second].d_cost > s.d_cost) {
        Node& item = nodes[it->second];
        item.cost -= item.d_cost - s.d_cost;
        item.d_cost = s.d_cost;
        item.parent = s.parent;
        open.Heapify();
      }
    }
  }
  if (goal < 0) return {};

  // The path's consecutive poses as primitives (pos_to_action).
  std::vector<int> path;
  for (int i = goal; i >= 0; i = nodes[i].parent) path.push_back(i);
  std::reverse(path.begin(), path.end());
  std::vector<CraftAction> actions;
  for (size_t t = 0; t + 1 < path.size(); ++t) {
    const Node& p = nodes[path[t]];
    const Node& q = nodes[path[t + 1]];
    if (Mod4(p.yaw + 1) == q.yaw) {
      actions.push_back(A::kRotateLeft);
    } else if (Mod4(p.yaw - 1) == q.yaw) {
      actions.push_back(A::kRotateRight);
    } else if (q.y == p.y && q.x == p.x + 1) {
      actions.push_back(A::kMoveRight);
    } else if (q.y == p.y && q.x == p.x - 1) {
      actions.push_back(A::kMoveLeft);
    } else if (q.x == p.x && q.y == p.y + 1) {
      actions.push_back(A::kMoveForward);
    } else if (q.x == p.x && q.y == p.y - 1) {
      actions.push_back(A::kMoveBack);
    } else {
      actions.push_back(A::kStop);
    }
  }
  return actions;
}

std::array<bool, kCraftNumActions> CraftEnv::ActionMask(int id) const {
  SEER_CHECK(id >= 0 && id < num_cars()) << "no car " << id;
  std::array<bool, kCraftNumActions> mask{};
  const Pose pose = PoseOf(id);
  for (int a = 0; a < kCraftNumActions; ++a) mask[a] = Valid(pose, id, static_cast<A>(a));
  for (A a : {A::kMoveForward, A::kMoveBack, A::kMoveLeft, A::kMoveRight}) {
    const auto g = GoalOf(id, a);
    if (!PlanTo(id, g[0], g[1], g[2]).empty()) mask[static_cast<int>(a)] = true;
  }
  return mask;
}

// ---- Effects (smartcar.py) ------------------------------------------------------------------

void CraftEnv::SetObjConfig(const CraftCar& c, bool state) {
  // The cell the body leans against, and the cell below the one past the foot.
  At(c.x + kDir[c.yaw][0], c.y + kDir[c.yaw][1], c.z).near_unfold_slope_body = state;
  const int d = Mod4(c.yaw + 2);
  At(c.x + 2 * kDir[d][0], c.y + 2 * kDir[d][1], c.z - 1).near_below_unfold_slope_foot = state;
}

void CraftEnv::Apply(int id, CraftAction a) {
  CraftCar& c = cars_[id];
  const int8_t self = static_cast<int8_t>(id);
  switch (a) {
    case A::kLift: {
      CraftCell obj = At(c.x, c.y, c.z);
      At(c.x, c.y, c.z) = Make(O::kAir);
      if (obj.type == O::kFoldedSlope) {
        At(c.x + kDir[obj.yaw][0], c.y + kDir[obj.yaw][1], c.z) = Make(O::kAir);
      }
      obj.near_unfold_slope_body = obj.near_below_unfold_slope_foot = false;
      c.is_lift = true;
      c.lift_obj = obj;
      At(c.x, c.y, c.z - 1).obj_on_it = self;
      break;
    }
    case A::kDrop: {
      CraftCell& placed = At(c.x, c.y, c.z);
      placed = c.lift_obj;
      if (c.lift_obj.type == O::kFoldedSlope) {
        const int y = c.lift_obj.yaw;
        At(c.x + kDir[y][0], c.y + kDir[y][1], c.z) = Make(O::kFoldedSlopeGear, y);
      }
      // A block records whether it props up an unfolded body or sits under a foot's end.
      if (c.lift_obj.type == O::kBlock) {
        CraftCell& block = At(c.x, c.y, c.z);
        for (int d = 0; d < 4; ++d) {
          const CraftCell& n = cell(c.x + kDir[d][0], c.y + kDir[d][1], c.z);
          if (n.type == O::kUnfoldedSlopeBody && d == n.yaw) {
            block.near_unfold_slope_body = true;
            break;
          }
        }
        for (int d = 0; d < 4; ++d) {
          const CraftCell& n = cell(c.x + kDir[d][0], c.y + kDir[d][1], c.z + 1);
          if (n.type == O::kUnfoldedSlopeFoot && std::abs(d - n.yaw) == 2) {
            block.near_below_unfold_slope_foot = true;
            break;
          }
        }
      }
      At(c.x, c.y, c.z - 1).obj_on_it = self;
      c.is_lift = false;
      c.lift_obj = CraftCell{};
      break;
    }
    case A::kFold:
    case A::kUnfold: {
      const bool unfold = a == A::kUnfold;
      const int d = Mod4(c.yaw + 2);
      At(c.x, c.y, c.z) = Make(unfold ? O::kUnfoldedSlopeBody : O::kFoldedSlope, d);
      const int nx = c.x + kDir[d][0], ny = c.y + kDir[d][1];
      At(nx, ny, c.z) = Make(unfold ? O::kUnfoldedSlopeFoot : O::kFoldedSlopeGear, d);
      At(nx, ny, c.z - 1).obj_on_it = unfold ? -2 : -1;
      SetObjConfig(c, unfold);
      break;
    }
    case A::kRotateLeft:
    case A::kRotateRight: {
      const int dir = a == A::kRotateLeft ? 1 : -1;
      c.yaw = Mod4(c.yaw + dir);
      if (c.is_lift && c.lift_obj.type == O::kFoldedSlope) {
        c.lift_obj.yaw = static_cast<int8_t>(Mod4(c.lift_obj.yaw + dir));
      }
      break;
    }
    case A::kStop:
      break;
    default: {
      const auto d = MoveArg(a);
      At(c.x, c.y, c.z - 1).obj_on_it = At(c.x, c.y, c.z).type == O::kAir ? -1 : -2;
      c.x += d[0];
      c.y += d[1];
      SlopeAfterMove(cell(c.x, c.y, c.z).type, cell(c.x, c.y, c.z - 1).type, c.z,
                     c.moving_over_slope);
      At(c.x, c.y, c.z - 1).obj_on_it = self;
      break;
    }
  }
}

void CraftEnv::ContinuePlan(int id) {
  // The next primitive runs if its mask allows; otherwise the plan is dropped.
  CraftCar& c = cars_[id];
  const A a = c.plan.front();
  if (Valid(PoseOf(id), id, a)) {
    Apply(id, a);
    c.plan.erase(c.plan.begin());
  } else {
    c.plan.clear();
  }
}

void CraftEnv::CarStep(int id, CraftAction a) {
  // Smartcar.step: a pending plan runs first and the action is ignored.
  if (!cars_[id].plan.empty()) {
    ContinuePlan(id);
    return;
  }
  if (IsHelperMove(a)) {
    const auto g = GoalOf(id, a);
    std::vector<A> plan = PlanTo(id, g[0], g[1], g[2]);
    if (plan.empty()) plan.push_back(A::kStop);  // get_actions of no path
    cars_[id].plan = std::move(plan);
    ContinuePlan(id);
    if (task_.options.plan == CraftPlan::kWholePlan) {
      while (!cars_[id].plan.empty()) ContinuePlan(id);
    }
    return;
  }
  // Other actions (and the diagonals, always masked) run only when valid.
  if (Valid(PoseOf(id), id, a)) Apply(id, a);
}

// ---- Reward (goal_env.py) -------------------------------------------------------------------

int CraftEnv::Diff() const {
  // Targets matched on levels 0..H-1 (a gear counts as a block), + 1 per design block on level 2,
  // + 8 when every target is matched.
  int hit = 0, diff = 0;
  for (const auto& t : blueprint_.design) {
    const CraftPoint& p = t.at;
    if (p.x >= 0 && p.y >= 0 && p.x < blueprint_.length && p.y < blueprint_.width && p.z >= 0 &&
        p.z < blueprint_.height) {
      const O type = cell(p.x, p.y, p.z).type;
      bool match = false;
      switch (t.kind) {
        case CraftDesignKind::kBlock:
          match = type == O::kBlock || type == O::kFoldedSlopeGear;
          break;
        case CraftDesignKind::kFoldedSlope:
          match = type == O::kFoldedSlope;
          break;
        case CraftDesignKind::kUnfoldedBody:
          match = type == O::kUnfoldedSlopeBody;
          break;
        case CraftDesignKind::kUnfoldedFoot:
          match = type == O::kUnfoldedSlopeFoot;
          break;
      }
      hit += match;
      diff += match;
    }
    if (t.kind == CraftDesignKind::kBlock && p.z == 2) ++diff;
  }
  if (hit == static_cast<int>(blueprint_.design.size())) diff += 8;
  return diff;
}

bool CraftEnv::BlueprintComplete() const { return Diff() == max_return(); }

int CraftEnv::max_return() const {
  // Every target, the level-2 design blocks' constant, and the completion bonus.
  int constant = 0;
  for (const auto& t : blueprint_.design) {
    constant += t.kind == CraftDesignKind::kBlock && t.at.z == 2;
  }
  return static_cast<int>(blueprint_.design.size()) + constant + 8;
}

// ---- Episodes -------------------------------------------------------------------------------

TimeStep CraftEnv::DoReset(uint64_t episode_seed) {
  BuildScene();
  order_rng_.Seed(episode_seed);
  order_.clear();
  steps_ = 0;
  last_diff_ = 0;
  turn_ = 0;
  started_ = true;
  truncated_ = false;
  Encode();
  return MakeTimeStep(0.0);
}

void CraftEnv::SetScene(const std::vector<CraftCell>& cells, const std::vector<CraftCar>& cars) {
  SEER_CHECK(cells.size() == grid_.size() || grid_.empty())
      << task_.name << ": SetScene needs " << nx_ * ny_ * nz_ << " cells";
  SEER_CHECK(static_cast<int>(cars.size()) == static_cast<int>(blueprint_.smartcars.size()))
      << task_.name << ": SetScene needs " << blueprint_.smartcars.size() << " cars";
  grid_ = cells;
  grid_.resize(static_cast<size_t>(nx_) * ny_ * nz_);
  cars_ = cars;
  steps_ = 0;
  last_diff_ = 0;
  turn_ = 0;
  started_ = true;
  truncated_ = false;
  Encode();
}

TimeStep CraftEnv::Step(const Action& action) {
  const int64_t n = std::get<Discrete>(spec_.action).n();
  if (action.index < 0 || action.index >= n) {
    throw Error(spec_.name + ": invalid action " + std::to_string(action.index) +
                " (valid actions are 0.." + std::to_string(n - 1) + ")");
  }
  if (!started_) throw Error(spec_.name + ": Step called before Reset");
  if (truncated_) {
    throw Error(spec_.name + ": Step called after the episode ended (truncated at step " +
                std::to_string(steps_) + "); call Reset first");
  }

  // The per-car actions of this step.
  std::vector<A> per_car(num_cars(), A::kStop);
  switch (task_.options.control) {
    case CraftControl::kJoint: {
      int64_t a = action.index;
      for (int i = num_cars() - 1; i >= 0; --i) {
        per_car[i] = static_cast<A>(a % kCraftNumActions);
        a /= kCraftNumActions;
      }
      break;
    }
    case CraftControl::kAlternate:
      per_car[turn_] = static_cast<A>(action.index);
      break;
    case CraftControl::kSingle:
      per_car[0] = static_cast<A>(action.index);
      break;
  }

  // The cars act in a random order (Fisher-Yates from the episode's stream).
  order_.resize(num_cars());
  for (int i = 0; i < num_cars(); ++i) order_[i] = i;
  for (int i = num_cars() - 1; i > 0; --i) {
    std::swap(order_[i], order_[order_rng_.Below(static_cast<uint64_t>(i) + 1)]);
  }
  for (int id : order_) CarStep(id, per_car[id]);

  const int diff = Diff();
  const double reward = diff - last_diff_;
  last_diff_ = diff;
  ++steps_;
  if (task_.options.control == CraftControl::kAlternate) turn_ = (turn_ + 1) % num_cars();
  truncated_ = steps_ >= spec_.max_episode_steps;
  Encode();
  return MakeTimeStep(reward);
}

// ---- Observation (craft_env.py _get_global_obs) ---------------------------------------------

void CraftEnv::Encode() {
  std::fill(obs_.begin(), obs_.end(), 0.0f);
  const int cars = num_cars(), slopes = blueprint_.slope_num, blocks = blueprint_.block_num;
  auto row = [&](int r) { return obs_.data() + static_cast<size_t>(r) * kObDim; };
  auto put = [&](float* v, int x, int y, int z, int kind_col, int yaw, bool lift) {
    v[0] = static_cast<float>(x), v[1] = static_cast<float>(y), v[2] = static_cast<float>(z);
    v[kind_col] = 1.0f;
    v[10] = static_cast<float>(yaw >> 1);  // yaw in binary: 0 (0,0), 1 (0,1), 2 (1,0), 3 (1,1)
    v[11] = static_cast<float>(yaw & 1);
    v[12] = lift ? 1.0f : 0.0f;
  };
  // Columns 3..9: smartcar, folded slope, unfolded body, unfolded foot, block, flag, goal.
  constexpr int kCar = 3, kFolded = 4, kBody = 5, kFoot = 6, kBlock = 7, kGoal = 9;
  const int own = task_.options.control == CraftControl::kAlternate ? turn_ : 0;
  const int folded0 = 1 + cars, body0 = folded0 + slopes, foot0 = body0 + slopes,
            block0 = foot0 + slopes, flag_row = block0 + blocks;
  int folded = 0, body = 0, foot = 0, block = 0;
  auto next = [&](int& count, int capacity, int first) {
    SEER_CHECK(count < capacity) << task_.name << ": more objects than observation rows";
    return row(first + count++);
  };
  for (int i = 0; i < cars; ++i) {
    const CraftCar& c = cars_[i];
    put(row(1 + i), c.x, c.y, c.z, kCar, c.yaw, c.is_lift);
    if (i == own) put(row(0), c.x, c.y, c.z, kCar, c.yaw, c.is_lift);
    // Carried objects come first, at their carrier's position.
    if (c.is_lift && c.lift_obj.type == O::kFoldedSlope) {
      put(next(folded, slopes, folded0), c.x, c.y, c.z, kFolded, c.lift_obj.yaw, false);
    } else if (c.is_lift && c.lift_obj.type == O::kBlock) {
      put(next(block, blocks, block0), c.x, c.y, c.z, kBlock, 0, false);
    }
  }
  // Then the grid, scanned x, y, z (levels 1..H).
  for (int x = 0; x < blueprint_.length; ++x) {
    for (int y = 0; y < blueprint_.width; ++y) {
      for (int z = 1; z <= blueprint_.height; ++z) {
        const CraftCell& k = cell(x, y, z);
        switch (k.type) {
          case O::kFoldedSlope:
            put(next(folded, slopes, folded0), x, y, z, kFolded, k.yaw, false);
            break;
          case O::kUnfoldedSlopeBody:
            put(next(body, slopes, body0), x, y, z, kBody, k.yaw, false);
            break;
          case O::kUnfoldedSlopeFoot:
            put(next(foot, slopes, foot0), x, y, z, kFoot, k.yaw, false);
            break;
          case O::kBlock:
            put(next(block, blocks, block0), x, y, z, kBlock, 0, false);
            break;
          default:
            break;
        }
      }
    }
  }
  // The flag row and the goal row both hold the goal vector.
  const CraftPoint& g = blueprint_.goal;
  put(row(flag_row), g.x, g.y, g.z, kGoal, 0, false);
  put(row(flag_row + 1), g.x, g.y, g.z, kGoal, 0, false);
}

TimeStep CraftEnv::MakeTimeStep(double reward) const {
  TimeStep ts;
  ts.observation =
      ObsView{DType::kFloat32, obs_.data(), nullptr, static_cast<int64_t>(obs_.size())};
  ts.reward = reward;
  ts.terminated = false;
  ts.truncated = truncated_;
  // Success: the blueprint stands at the end of the episode (the maximum return).
  ts.info.success = truncated_ && BlueprintComplete();
  return ts;
}

// ---- State ----------------------------------------------------------------------------------

namespace {

void PutCell(ByteWriter& w, const CraftCell& c) {
  w.Put<uint8_t>(static_cast<uint8_t>(c.type));
  w.Put<int8_t>(c.yaw);
  w.Put<int8_t>(c.obj_on_it);
  w.Put<uint8_t>(c.near_unfold_slope_body);
  w.Put<uint8_t>(c.near_below_unfold_slope_foot);
}

CraftCell GetCell(ByteReader& r, int cars, const std::string& bad) {
  CraftCell c;
  const uint8_t type = r.Get<uint8_t>();
  c.yaw = r.Get<int8_t>();
  c.obj_on_it = r.Get<int8_t>();
  const uint8_t near_body = r.Get<uint8_t>(), near_foot = r.Get<uint8_t>();
  if (type > static_cast<uint8_t>(O::kUnfoldedSlopeFoot) || c.yaw < 0 || c.yaw > 3 ||
      c.obj_on_it < -2 || c.obj_on_it >= cars || near_body > 1 || near_foot > 1) {
    throw Error(bad + "invalid cell");
  }
  c.type = static_cast<O>(type);
  c.near_unfold_slope_body = near_body;
  c.near_below_unfold_slope_foot = near_foot;
  return c;
}

}  // namespace

std::vector<uint8_t> CraftEnv::DoState() const {
  ByteWriter w;
  w.Put<uint8_t>(started_);
  w.Put<uint64_t>(grid_.size());
  for (const CraftCell& c : grid_) PutCell(w, c);
  w.Put<uint64_t>(cars_.size());
  for (const CraftCar& c : cars_) {
    for (int v : {c.x, c.y, c.z, c.yaw, c.moving_over_slope}) w.Put<int32_t>(v);
    w.Put<uint8_t>(c.is_lift);
    PutCell(w, c.lift_obj);
    w.Put<uint64_t>(c.plan.size());
    for (A a : c.plan) w.Put<int8_t>(static_cast<int8_t>(a));
  }
  w.Put<uint64_t>(order_.size());
  for (int i : order_) w.Put<int32_t>(i);
  for (uint64_t s : order_rng_.state()) w.Put<uint64_t>(s);
  w.Put<int32_t>(steps_);
  w.Put<int32_t>(last_diff_);
  w.Put<int32_t>(turn_);
  w.Put<uint8_t>(truncated_);
  return w.Take();
}

TimeStep CraftEnv::DoRestore(std::span<const uint8_t> data) {
  // Read and check everything into locals first, so bad data leaves the env unchanged.
  ByteReader r(data, spec_.name + " state");
  const std::string bad = spec_.name + " state: ";
  const int cars_n = static_cast<int>(blueprint_.smartcars.size());
  const uint8_t started = r.Get<uint8_t>();
  const uint64_t cells = r.Get<uint64_t>();
  const size_t expected_cells = started ? static_cast<size_t>(nx_) * ny_ * nz_ : 0;
  if (started > 1 || cells != expected_cells) {
    throw Error(bad + "grid size does not match the task");
  }
  std::vector<CraftCell> grid;
  for (uint64_t i = 0; i < cells; ++i) grid.push_back(GetCell(r, cars_n, bad));
  const uint64_t ncars = r.Get<uint64_t>();
  if (ncars != (started ? static_cast<uint64_t>(cars_n) : 0)) {
    throw Error(bad + "wrong number of cars");
  }
  std::vector<CraftCar> cars(ncars);
  for (CraftCar& c : cars) {
    c.x = r.Get<int32_t>(), c.y = r.Get<int32_t>(), c.z = r.Get<int32_t>();
    c.yaw = r.Get<int32_t>(), c.moving_over_slope = r.Get<int32_t>();
    const uint8_t lift = r.Get<uint8_t>();
    c.lift_obj = GetCell(r, cars_n, bad);
    const uint64_t plan = r.Get<uint64_t>();
    if (plan > 64) throw Error(bad + "plan too long");
    for (uint64_t i = 0; i < plan; ++i) {
      const int8_t a = r.Get<int8_t>();
      if (a < 0 || a >= kCraftNumActions) throw Error(bad + "invalid planned action");
      c.plan.push_back(static_cast<A>(a));
    }
    if (lift > 1 || c.x < 0 || c.x >= blueprint_.length || c.y < 0 || c.y >= blueprint_.width ||
        c.z < 1 || c.z > blueprint_.height || c.yaw < 0 || c.yaw > 3 || c.moving_over_slope < 0 ||
        c.moving_over_slope > 2) {
      throw Error(bad + "invalid car");
    }
    c.is_lift = lift;
  }
  const uint64_t norder = r.Get<uint64_t>();
  if (norder != 0 && norder != ncars) throw Error(bad + "invalid car order");
  std::vector<int> order(norder);
  for (int& i : order) {
    i = r.Get<int32_t>();
    if (i < 0 || i >= cars_n) throw Error(bad + "invalid car order");
  }
  Rng::State rng;
  for (uint64_t& s : rng) s = r.Get<uint64_t>();
  const int steps = r.Get<int32_t>(), last_diff = r.Get<int32_t>(), turn = r.Get<int32_t>();
  const uint8_t truncated = r.Get<uint8_t>();
  r.ExpectEnd();
  if (steps < 0 || steps > spec_.max_episode_steps || turn < 0 || turn >= cars_n || truncated > 1 ||
      (truncated && steps != spec_.max_episode_steps) || last_diff < 0 ||
      last_diff > max_return()) {
    throw Error(bad + "inconsistent counters");
  }

  grid_ = std::move(grid);
  cars_ = std::move(cars);
  order_ = std::move(order);
  order_rng_.set_state(rng);
  steps_ = steps;
  last_diff_ = last_diff;
  turn_ = turn;
  started_ = started;
  truncated_ = truncated;
  if (started_) {
    Encode();
  } else {
    std::fill(obs_.begin(), obs_.end(), 0.0f);
  }
  return MakeTimeStep(0.0);
}

// ---- Text -----------------------------------------------------------------------------------

namespace {

char ObjectChar(const CraftCell& c) {
  switch (c.type) {
    case O::kAir:
      return '.';
    case O::kGround:
      return '_';
    case O::kWall:
      return '#';
    case O::kBlock:
      return 'B';
    case O::kFlag:
      return 'F';
    case O::kFoldedSlope:
      return 'S';
    case O::kFoldedSlopeGear:
      return 'g';
    case O::kUnfoldedSlopeBody:
      return 'U';
    case O::kUnfoldedSlopeFoot:
      return 'u';
  }
  return '?';
}

constexpr char kHeading[4] = {'>', '^', '<', 'v'};
constexpr const char* kObjectNames[] = {"air",   "ground",        "wall",
                                        "block", "flag",          "folded slope",
                                        "gear",  "unfolded body", "unfolded foot"};
constexpr const char* kDesignNames[] = {"block", "folded slope", "unfolded body", "unfolded foot"};

}  // namespace

std::string CraftEnv::ToText() const {
  std::string text;
  if (!started_) return "(not started)\n";
  // One row per y, north (+y) on top; each cell shows levels 1..H bottom-up, then the car in that
  // column (id and heading, '*' when carrying) or spaces.
  for (int y = blueprint_.width - 1; y >= 0; --y) {
    text += "y=" + std::to_string(y) + " ";
    for (int x = 0; x < blueprint_.length; ++x) {
      for (int z = 1; z <= blueprint_.height; ++z) text += ObjectChar(cell(x, y, z));
      std::string car = "   ";
      for (int i = 0; i < num_cars(); ++i) {
        if (cars_[i].x == x && cars_[i].y == y) {
          car[0] = static_cast<char>('0' + i);
          car[1] = kHeading[cars_[i].yaw];
          car[2] = cars_[i].is_lift ? '*' : ' ';
        }
      }
      text += car + (x + 1 < blueprint_.length ? " " : "");
    }
    text += '\n';
  }
  text += "    ";
  for (int x = 0; x < blueprint_.length; ++x) text += "x=" + std::to_string(x) + "    ";
  text += '\n';
  for (int i = 0; i < num_cars(); ++i) {
    const CraftCar& c = cars_[i];
    text += "car " + std::to_string(i) + " at " + Pos(c.x, c.y, c.z) + " yaw " +
            std::to_string(c.yaw) + " (" + kHeading[c.yaw] + ")";
    if (c.is_lift) {
      text += ", carrying a " + std::string(kObjectNames[static_cast<int>(c.lift_obj.type)]);
    }
    if (c.moving_over_slope != 0) {
      text += c.moving_over_slope == 1 ? ", on a slope foot" : ", on a slope body";
    }
    if (!c.plan.empty()) text += ", " + std::to_string(c.plan.size()) + " planned primitives left";
    text += '\n';
  }
  text += "design:";
  for (const auto& t : blueprint_.design) {
    text += std::string(" ") + kDesignNames[static_cast<int>(t.kind)] + " " +
            Pos(t.at.x, t.at.y, t.at.z);
  }
  text += "\nstep " + std::to_string(steps_) + "/" + std::to_string(spec_.max_episode_steps) +
          ", diff " + std::to_string(Diff()) + " of " + std::to_string(max_return()) +
          (BlueprintComplete() ? ", blueprint complete" : "") + "\n";
  return text;
}

namespace {

CraftAction ParseCraftCarAction(char ch, size_t pos) {
  switch (ch) {
    case 'w':
      return A::kMoveForward;
    case 's':
      return A::kMoveBack;
    case 'a':
      return A::kMoveLeft;
    case 'd':
      return A::kMoveRight;
    case 'q':
      return A::kMoveForwardLeft;
    case 'e':
      return A::kMoveForwardRight;
    case 'z':
      return A::kMoveBackLeft;
    case 'c':
      return A::kMoveBackRight;
    case 'L':
      return A::kLift;
    case 'D':
      return A::kDrop;
    case 'F':
      return A::kFold;
    case 'U':
      return A::kUnfold;
    case '<':
      return A::kRotateLeft;
    case '>':
      return A::kRotateRight;
    case '.':
      return A::kStop;
    default: {
      char buf[16];
      if (std::isprint(static_cast<unsigned char>(ch))) {
        std::snprintf(buf, sizeof(buf), "'%c'", ch);
      } else {
        std::snprintf(buf, sizeof(buf), "0x%02x", static_cast<unsigned char>(ch));
      }
      throw Error("CraftEnv actions: invalid character " + std::string(buf) + " at position " +
                  std::to_string(pos + 1) +
                  " (expected w s a d move +y/-y/-x/+x, q e z c diagonals, L lift, D drop, "
                  "F fold, U unfold, < > rotate left/right, . stop)");
    }
  }
}

}  // namespace

std::vector<CraftAction> ParseCraftCarActions(std::string_view text) {
  std::vector<CraftAction> actions;
  for (size_t i = 0; i < text.size(); ++i) {
    if (std::isspace(static_cast<unsigned char>(text[i]))) continue;
    actions.push_back(ParseCraftCarAction(text[i], i));
  }
  return actions;
}

std::vector<int64_t> ParseCraftActions(std::string_view text, const CraftEnv& env) {
  const std::vector<CraftAction> per_car = ParseCraftCarActions(text);
  const int k = env.cars_per_action();
  if (per_car.size() % k != 0) {
    throw Error("CraftEnv actions: " + env.task().name + " takes " + std::to_string(k) +
                " car actions per step (car 0 first), got " + std::to_string(per_car.size()) +
                " in all");
  }
  std::vector<int64_t> actions;
  for (size_t i = 0; i < per_car.size(); i += k) {
    actions.push_back(env.EncodeAction(std::span<const CraftAction>(per_car).subspan(i, k)));
  }
  return actions;
}

}  // namespace seer

// ---- Rendering ------------------------------------------------------------------------------

namespace seer {
namespace {

using Rgb = std::array<uint8_t, 3>;

// Colours of the top view: the ground, blocks darker with each level, slopes in blues.
constexpr Rgb kGroundColour = {228, 226, 214};
constexpr Rgb kBlockColours[3] = {{196, 146, 86}, {146, 98, 48}, {96, 62, 26}};
constexpr Rgb kFoldedColour = {70, 130, 200};
constexpr Rgb kGearColour = {150, 185, 230};
constexpr Rgb kBodyColour = {40, 80, 160};
constexpr Rgb kFootColour = {110, 150, 215};
constexpr Rgb kFlagColour = {230, 200, 40};
constexpr Rgb kGridColour = {90, 90, 90};
constexpr Rgb kTargetColour = {220, 40, 40};
constexpr Rgb kMatchedColour = {30, 170, 60};
constexpr Rgb kCarColours[2] = {{245, 120, 20}, {160, 60, 210}};
constexpr Rgb kHeadingColour = {20, 20, 20};

Rgb ObjectColour(const CraftCell& c, int z) {
  switch (c.type) {
    case CraftObject::kBlock:
      return kBlockColours[std::clamp(z - 1, 0, 2)];
    case CraftObject::kFoldedSlope:
      return kFoldedColour;
    case CraftObject::kFoldedSlopeGear:
      return kGearColour;
    case CraftObject::kUnfoldedSlopeBody:
      return kBodyColour;
    case CraftObject::kUnfoldedSlopeFoot:
      return kFootColour;
    case CraftObject::kFlag:
      return kFlagColour;
    default:
      return kGroundColour;
  }
}

// Whether (u, v) in cell units around the centre lies on the bar from the centre towards yaw.
bool OnBar(double u, double v, int yaw, double length, double half_width) {
  const double along = u * kDir[yaw][0] + v * kDir[yaw][1];
  const double across = -u * kDir[yaw][1] + v * kDir[yaw][0];
  return along >= 0 && along <= length && std::abs(across) <= half_width;
}

}  // namespace

Image CraftEnv::Render(int width, int height) const {
  if (width < 1 || height < 1) {
    throw Error(spec_.name + ": Render needs a positive size, got " + std::to_string(width) + "x" +
                std::to_string(height));
  }
  Image image(width, height);
  const int L = blueprint_.length, W = blueprint_.width;
  for (int py = 0; py < height; ++py) {
    for (int px = 0; px < width; ++px) {
      // The cell under the pixel (north up) and the position inside it, centred, in cell units.
      const double fx = (px + 0.5) * L / width, fy = W - (py + 0.5) * W / height;
      const int x = std::clamp(static_cast<int>(fx), 0, L - 1);
      const int y = std::clamp(static_cast<int>(fy), 0, W - 1);
      const double u = fx - x - 0.5, v = fy - y - 0.5;
      Rgb colour = kGroundColour;
      if (started_) {
        // The top-most object of the column, its slope direction as a white bar.
        for (int z = blueprint_.height; z >= 1; --z) {
          const CraftCell& c = cell(x, y, z);
          if (c.type == CraftObject::kAir) continue;
          colour = ObjectColour(c, z);
          const bool sloped = c.type == CraftObject::kFoldedSlope ||
                              c.type == CraftObject::kUnfoldedSlopeBody ||
                              c.type == CraftObject::kUnfoldedSlopeFoot;
          if (sloped && OnBar(u, v, c.yaw, 0.42, 0.05)) colour = {255, 255, 255};
          break;
        }
        // Design targets: a frame, red while unmatched, green once matched.
        const double edge = std::max(std::abs(u), std::abs(v));
        for (const auto& t : blueprint_.design) {
          if (t.at.x != x || t.at.y != y || edge < 0.40) continue;
          const O type = cell(x, y, t.at.z).type;
          const bool matched =
              (t.kind == CraftDesignKind::kBlock &&
               (type == O::kBlock || type == O::kFoldedSlopeGear)) ||
              (t.kind == CraftDesignKind::kFoldedSlope && type == O::kFoldedSlope) ||
              (t.kind == CraftDesignKind::kUnfoldedBody && type == O::kUnfoldedSlopeBody) ||
              (t.kind == CraftDesignKind::kUnfoldedFoot && type == O::kUnfoldedSlopeFoot);
          colour = matched ? kMatchedColour : kTargetColour;
          if (!matched) break;
        }
        // Cars: a disc (with a ring per level above the ground), the heading as a dark bar, the
        // carried object as a square in its colour.
        for (int i = 0; i < num_cars(); ++i) {
          const CraftCar& c = cars_[i];
          if (c.x != x || c.y != y) continue;
          const double r = std::hypot(u, v);
          if (r <= 0.30) {
            colour = kCarColours[i % 2];
            if (c.z >= 2 && r >= 0.24) colour = {255, 255, 255};
            if (c.is_lift && std::abs(u) <= 0.12 && std::abs(v) <= 0.12) {
              colour = ObjectColour(c.lift_obj, c.z);
            }
          }
          if (OnBar(u, v, c.yaw, 0.46, 0.06) && r > 0.12) colour = kHeadingColour;
        }
      }
      // Thin grid lines between cells.
      const double lw = std::max(0.5 * L / width, 0.015);
      if (std::abs(std::abs(u) - 0.5) < lw || std::abs(std::abs(v) - 0.5) < lw) {
        colour = kGridColour;
      }
      std::copy(colour.begin(), colour.end(), image.pixel(px, py));
    }
  }
  return image;
}

}  // namespace seer
