#include "seer/envs/mujoco/physics.h"

#include <algorithm>
#include <cstring>
#include <mutex>

#include "seer/core/error.h"
#include "seer/envs/mujoco/models.h"

namespace seer {
namespace {

// Size of the error buffer mj_loadXML fills.
constexpr int kErrorBufferSize = 1024;

thread_local std::string last_warning;

// MuJoCo calls this for fatal errors (it must not return, or MuJoCo exits the process).
void ThrowMujocoError(const char* message) { throw Error(std::string("MuJoCo error: ") + message); }

void KeepMujocoWarning(const char* message) { last_warning = message; }

struct VfsDeleter {
  void operator()(mjVFS* vfs) const {
    mj_deleteVFS(vfs);
    delete vfs;
  }
};

}  // namespace

void InstallMujocoHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = ThrowMujocoError;
    mju_user_warning = KeepMujocoWarning;
  });
}

const std::string& LastMujocoWarning() { return last_warning; }

std::vector<std::string> BuiltinModelNames() {
  std::vector<std::string> names;
  for (const EmbeddedModel& m : EmbeddedModels()) names.emplace_back(m.name);
  return names;
}

std::string_view BuiltinModelXml(std::string_view name) {
  for (const EmbeddedModel& m : EmbeddedModels()) {
    if (m.name == name) return m.xml;
  }
  std::string known;
  for (const auto& n : BuiltinModelNames()) known += (known.empty() ? "" : ", ") + n;
  throw Error("unknown built-in MuJoCo model '" + std::string(name) + "' (models: " + known + ")");
}

MjModelPtr LoadModelFromXml(std::string_view name, std::string_view xml) {
  InstallMujocoHandlers();
  if (name.empty() || name.size() >= mjMAXVFSNAME) {
    throw Error("MuJoCo model: invalid file name '" + std::string(name) + "'");
  }
  // The text goes into a one-file virtual file system (mjVFS is large: keep it on the heap).
  std::unique_ptr<mjVFS, VfsDeleter> vfs(new mjVFS);
  mj_defaultVFS(vfs.get());
  const std::string file(name);
  if (mj_makeEmptyFileVFS(vfs.get(), file.c_str(), static_cast<int>(xml.size())) != 0) {
    throw Error(file + ": cannot create a MuJoCo virtual file");
  }
  const int i = mj_findFileVFS(vfs.get(), file.c_str());
  SEER_CHECK(i >= 0) << file << ": virtual file not found";
  std::memcpy(vfs->filedata[i], xml.data(), xml.size());

  char error[kErrorBufferSize] = "";
  mjModel* m = mj_loadXML(file.c_str(), vfs.get(), error, kErrorBufferSize);
  if (m == nullptr) throw Error(file + ": MuJoCo could not load the model: " + error);
  return MjModelPtr(m);
}

MjModelPtr LoadBuiltinModel(std::string_view name) {
  return LoadModelFromXml(name, BuiltinModelXml(name));
}

MjModelPtr LoadModelFromFile(const std::string& path) {
  InstallMujocoHandlers();
  char error[kErrorBufferSize] = "";
  mjModel* m = mj_loadXML(path.c_str(), nullptr, error, kErrorBufferSize);
  if (m == nullptr) throw Error(path + ": MuJoCo could not load the model: " + error);
  return MjModelPtr(m);
}

MjDataPtr MakeData(const mjModel* model) {
  InstallMujocoHandlers();
  mjData* d = mj_makeData(model);
  if (d == nullptr) throw Error("MuJoCo could not allocate mjData");
  return MjDataPtr(d);
}

MjWarningCounts WarningCounts(const mjData* d) {
  MjWarningCounts counts;
  for (int i = 0; i < mjNWARNING; ++i) counts[i] = d->warning[i].number;
  return counts;
}

int NewPhysicsWarning(const mjData* d, const MjWarningCounts& before) {
  for (int i = 0; i < mjNWARNING; ++i) {
    if (i != mjWARN_VGEOMFULL && d->warning[i].number > before[i]) return i;
  }
  return -1;
}

std::string_view WarningName(int warning) {
  switch (warning) {
    case mjWARN_INERTIA:
      return "singular inertia";
    case mjWARN_CONTACTFULL:
      return "contact buffer full";
    case mjWARN_CNSTRFULL:
      return "constraint buffer full";
    case mjWARN_VGEOMFULL:
      return "visual geom buffer full";
    case mjWARN_BADQPOS:
      return "bad qpos";
    case mjWARN_BADQVEL:
      return "bad qvel";
    case mjWARN_BADQACC:
      return "bad qacc";
    case mjWARN_BADCTRL:
      return "bad ctrl";
    default:
      return "unknown warning";
  }
}

std::string DescribeWarning(const mjData* d, int warning) {
  return "MuJoCo warning (" + std::string(WarningName(warning)) +
         "): " + mju_warningText(warning, d->warning[warning].lastinfo);
}

}  // namespace seer
