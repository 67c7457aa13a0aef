// MuJoCo models and data owned by RAII handles, loading that turns MuJoCo errors into
// seer::Error naming the file, and the physics warnings a step can raise.
//
// The project's MJCF models (models/*.xml) are compiled into the library, so programs need no
// data files: LoadBuiltinModel("cheetah.xml") loads one through MuJoCo's virtual file system.
// MuJoCo's global error handler is replaced by one that throws seer::Error, and its warning
// handler by one that keeps the last message instead of writing MUJOCO_LOG.TXT.
#pragma once

#include <mujoco/mujoco.h>

#include <array>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace seer {

struct MjModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct MjDataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using MjModelPtr = std::unique_ptr<mjModel, MjModelDeleter>;
using MjDataPtr = std::unique_ptr<mjData, MjDataDeleter>;

// Installs the throwing error handler and the quiet warning handler (idempotent, thread-safe).
void InstallMujocoHandlers();

// Names of the built-in models ("cheetah.xml", ...).
std::vector<std::string> BuiltinModelNames();
// The MJCF text of a built-in model; throws seer::Error for an unknown name.
std::string_view BuiltinModelXml(std::string_view name);

// Compiles MJCF text; `name` is the file name shown in errors (and used for the VFS entry).
MjModelPtr LoadModelFromXml(std::string_view name, std::string_view xml);
// Compiles a built-in model.
MjModelPtr LoadBuiltinModel(std::string_view name);
// Compiles an MJCF file from disk.
MjModelPtr LoadModelFromFile(const std::string& path);
// Fresh data for `model`; throws seer::Error when MuJoCo cannot allocate it.
MjDataPtr MakeData(const mjModel* model);

// Per-warning counters of an mjData (mjtWarning order), to see what a step raised.
using MjWarningCounts = std::array<int, mjNWARNING>;
MjWarningCounts WarningCounts(const mjData* d);
// The first warning whose counter grew from `before` to now and that invalidates the physics
// (everything except mjWARN_VGEOMFULL, which concerns rendering only); -1 when none.
int NewPhysicsWarning(const mjData* d, const MjWarningCounts& before);
// "bad qacc"-style name of a warning, and MuJoCo's own text for its last occurrence.
std::string_view WarningName(int warning);
std::string DescribeWarning(const mjData* d, int warning);

// The last message MuJoCo passed to its warning handler on this thread (empty when none).
const std::string& LastMujocoWarning();

}  // namespace seer
