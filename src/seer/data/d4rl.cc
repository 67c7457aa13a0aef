#include "seer/data/d4rl.h"

#include <xxhash.h>

#include <fcntl.h>
#include <hdf5.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cinttypes>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <cmath>
#include <filesystem>
#include <functional>
#include <optional>
#include <span>
#include <sstream>
#include <utility>

#include "seer/core/error.h"
#include "seer/core/fs.h"

namespace seer::data {
namespace {

// The root attribute that holds ContentChecksum in files seer writes.
constexpr const char* kChecksumAttribute = "seer_content_xxh64";

// ---- HDF5 handles ------------------------------------------------------------------------------

// Owns an HDF5 identifier and closes it with the matching H5?close.
class Hid {
 public:
  Hid() = default;
  Hid(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  Hid(Hid&& o) noexcept : id_(std::exchange(o.id_, -1)), close_(o.close_) {}
  Hid& operator=(Hid&& o) noexcept {
    Reset();
    id_ = std::exchange(o.id_, -1);
    close_ = o.close_;
    return *this;
  }
  ~Hid() { Reset(); }
  hid_t get() const { return id_; }
  bool ok() const { return id_ >= 0; }

 private:
  void Reset() {
    if (id_ >= 0 && close_ != nullptr) close_(id_);
    id_ = -1;
  }
  hid_t id_ = -1;
  herr_t (*close_)(hid_t) = nullptr;
};

// HDF5 prints its error stack to stderr by default; seer reports errors itself.
void SilenceHdf5() {
  static const bool done = [] {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    return true;
  }();
  (void)done;
}

enum class ColumnKind { kFloat, kBool };

// The D4RL keys seer reads, with their rank and element kind.
struct ColumnSpec {
  const char* key;
  int rank;
  ColumnKind kind;
  bool required;
};
constexpr ColumnSpec kObservations{"observations", 2, ColumnKind::kFloat, true};
constexpr ColumnSpec kActions{"actions", 2, ColumnKind::kFloat, true};
constexpr ColumnSpec kRewards{"rewards", 1, ColumnKind::kFloat, true};
constexpr ColumnSpec kTerminals{"terminals", 1, ColumnKind::kBool, true};
constexpr ColumnSpec kTimeouts{"timeouts", 1, ColumnKind::kBool, true};
constexpr ColumnSpec kNextObservations{"next_observations", 2, ColumnKind::kFloat, false};
constexpr ColumnSpec kQpos{"infos/qpos", 2, ColumnKind::kFloat, false};
constexpr ColumnSpec kQvel{"infos/qvel", 2, ColumnKind::kFloat, false};
constexpr ColumnSpec kLogProbs{"infos/action_log_probs", 1, ColumnKind::kFloat, false};

std::string ShapeText(const std::vector<int64_t>& dims) {
  if (dims.empty()) return "scalar";
  std::string s = "(";
  for (size_t i = 0; i < dims.size(); ++i) s += (i ? ", " : "") + std::to_string(dims[i]);
  return s + (dims.size() == 1 ? ",)" : ")");
}

// Human-readable dtype of an HDF5 type, in numpy's words where there is one.
std::string TypeText(hid_t type) {
  const H5T_class_t cls = H5Tget_class(type);
  const size_t size = H5Tget_size(type);
  switch (cls) {
    case H5T_FLOAT:
      return "float" + std::to_string(8 * size);
    case H5T_INTEGER:
      return std::string(H5Tget_sign(type) == H5T_SGN_NONE ? "uint" : "int") +
             std::to_string(8 * size);
    case H5T_ENUM: {
      Hid super(H5Tget_super(type), H5Tclose);
      const bool is_bool = size == 1 && H5Tget_nmembers(type) == 2;
      return is_bool ? "bool" : "enum of " + TypeText(super.get());
    }
    case H5T_STRING:
      return H5Tis_variable_str(type) > 0 ? "string" : "string" + std::to_string(size);
    default:
      return "other";
  }
}

// An open file being read, with the path for messages.
class Reader {
 public:
  explicit Reader(std::string path) : path_(std::move(path)) {
    SilenceHdf5();
    if (!std::filesystem::exists(path_)) throw Error(path_ + ": no such file");
    if (H5Fis_hdf5(path_.c_str()) <= 0) throw Error(path_ + ": not an HDF5 file");
    file_ = Hid(H5Fopen(path_.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
    if (!file_.ok()) throw Error(path_ + ": cannot open the HDF5 file");
    file_bytes_ = static_cast<double>(std::filesystem::file_size(path_));
  }

  const std::string& path() const { return path_; }
  hid_t file() const { return file_.get(); }

  [[noreturn]] void Fail(const std::string& key, const std::string& what) const {
    throw Error(path_ + ": key '" + key + "': " + what);
  }

  // True when `key` (a/b/c) names a dataset of the file.
  bool HasDataset(const std::string& key) const {
    size_t pos = 0;
    while (true) {
      pos = key.find('/', pos);
      const std::string prefix = key.substr(0, pos);
      if (H5Lexists(file(), prefix.c_str(), H5P_DEFAULT) <= 0) return false;
      if (pos == std::string::npos) break;
      ++pos;
    }
    Hid obj(H5Oopen(file(), key.c_str(), H5P_DEFAULT), H5Oclose);
    return obj.ok() && H5Iget_type(obj.get()) == H5I_DATASET;
  }

  // The root group's string attribute `name` ("" when there is none); a damaged one is an error.
  std::string RootStringAttribute(const char* name) const {
    if (H5Aexists(file(), name) <= 0) return "";
    Hid attr(H5Aopen(file(), name, H5P_DEFAULT), H5Aclose);
    if (!attr.ok()) Fail(name, "cannot open the attribute");
    Hid type(H5Aget_type(attr.get()), H5Tclose);
    Hid space(H5Aget_space(attr.get()), H5Sclose);
    if (!type.ok() || H5Tget_class(type.get()) != H5T_STRING || H5Tis_variable_str(type.get()) > 0 ||
        !space.ok() || H5Sget_simple_extent_type(space.get()) != H5S_SCALAR) {
      Fail(name, "the attribute is not a fixed-length string");
    }
    const size_t size = H5Tget_size(type.get());
    if (size == 0 || size > 64) Fail(name, "the attribute has " + std::to_string(size) + " bytes");
    std::string text(size, '\0');
    if (H5Aread(attr.get(), type.get(), text.data()) < 0) Fail(name, "cannot read the attribute");
    text.resize(std::strlen(text.c_str()));
    return text;
  }

  Hid Open(const std::string& key) const {
    Hid ds(H5Dopen2(file(), key.c_str(), H5P_DEFAULT), H5Dclose);
    if (!ds.ok()) Fail(key, "cannot open the dataset");
    return ds;
  }

  static std::vector<int64_t> Dims(hid_t ds) {
    Hid space(H5Dget_space(ds), H5Sclose);
    const int rank = H5Sget_simple_extent_ndims(space.get());
    std::vector<hsize_t> dims(std::max(rank, 0));
    if (rank > 0) H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
    return std::vector<int64_t>(dims.begin(), dims.end());
  }

  // Reads a float column of `spec.rank` with `rows` rows (-1: any), checking that every value
  // is finite. Returns its dims; `type` receives the file's float type.
  std::vector<int64_t> ReadFloats(const ColumnSpec& spec, int64_t rows, std::vector<float>& out,
                                  FloatType* type) const {
    Hid ds = Open(spec.key);
    const std::vector<int64_t> dims = CheckShape(ds.get(), spec, rows);
    Hid ftype(H5Dget_type(ds.get()), H5Tclose);
    if (H5Tget_class(ftype.get()) != H5T_FLOAT) {
      Fail(spec.key, "dtype " + TypeText(ftype.get()) + ", expected float32 or float64");
    }
    const size_t size = H5Tget_size(ftype.get());
    if (size != 4 && size != 8) Fail(spec.key, "dtype " + TypeText(ftype.get()) + " unsupported");
    if (type != nullptr) *type = size == 8 ? FloatType::kFloat64 : FloatType::kFloat32;
    const int64_t count = CheckedCount(ds.get(), spec.key, dims, size);
    const int64_t cols = spec.rank == 2 ? dims[1] : 1;
    auto non_finite = [&](int64_t i, double value) {
      std::ostringstream what;
      what << "non-finite value " << value << " at row " << i / cols;
      if (spec.rank == 2) what << ", column " << i % cols;
      if (std::isfinite(value)) what << " (beyond float32's range)";
      Fail(spec.key, what.str());
    };
    out.resize(count);
    if (size == 4) {
      // float32 files land in place.
      if (count > 0 &&
          H5Dread(ds.get(), H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0) {
        Fail(spec.key, "cannot read the data (corrupt file or missing filter)");
      }
      for (int64_t i = 0; i < count; ++i) {
        if (!std::isfinite(out[i])) non_finite(i, out[i]);
      }
      return dims;
    }
    // float64 files are read as double and checked before narrowing (a finite double can
    // overflow a float).
    std::vector<double> wide(count);
    if (count > 0 &&
        H5Dread(ds.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, wide.data()) < 0) {
      Fail(spec.key, "cannot read the data (corrupt file or missing filter)");
    }
    for (int64_t i = 0; i < count; ++i) {
      out[i] = static_cast<float>(wide[i]);
      if (!std::isfinite(out[i])) non_finite(i, wide[i]);
    }
    return dims;
  }

  // Reads a bool column: numpy bool (HDF5 enum of int8) or a one-byte integer, values 0 or 1.
  void ReadBools(const ColumnSpec& spec, int64_t rows, std::vector<uint8_t>& out) const {
    Hid ds = Open(spec.key);
    const std::vector<int64_t> dims = CheckShape(ds.get(), spec, rows);
    CheckedCount(ds.get(), spec.key, dims, 1);
    Hid ftype(H5Dget_type(ds.get()), H5Tclose);
    const H5T_class_t cls = H5Tget_class(ftype.get());
    if (!((cls == H5T_ENUM || cls == H5T_INTEGER) && H5Tget_size(ftype.get()) == 1)) {
      Fail(spec.key, "dtype " + TypeText(ftype.get()) + ", expected bool");
    }
    Hid mem(H5Tget_native_type(ftype.get(), H5T_DIR_ASCEND), H5Tclose);
    out.resize(rows);
    if (rows > 0 && H5Dread(ds.get(), mem.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0) {
      Fail(spec.key, "cannot read the data (corrupt file or missing filter)");
    }
    for (int64_t i = 0; i < rows; ++i) {
      if (out[i] > 1) Fail(spec.key, "value " + std::to_string(out[i]) + " at row " +
                                         std::to_string(i) + " is not a bool");
    }
  }

  // Every dataset under `group` (recursively), as paths relative to it, in name order.
  std::vector<std::string> DatasetsUnder(const std::string& group) const {
    std::vector<std::string> names;
    Hid g(H5Gopen2(file(), group.c_str(), H5P_DEFAULT), H5Gclose);
    if (!g.ok()) return names;
    auto visit = [](hid_t loc, const char* name, const H5L_info_t*, void* data) -> herr_t {
      Hid obj(H5Oopen(loc, name, H5P_DEFAULT), H5Oclose);
      if (obj.ok() && H5Iget_type(obj.get()) == H5I_DATASET) {
        static_cast<std::vector<std::string>*>(data)->push_back(name);
      }
      return 0;
    };
    H5Lvisit(g.get(), H5_INDEX_NAME, H5_ITER_INC, visit, &names);
    return names;
  }

  MetadataEntry ReadMetadata(const std::string& name) const {
    const std::string key = "metadata/" + name;
    Hid ds = Open(key);
    MetadataEntry e;
    e.name = name;
    e.shape = Dims(ds.get());
    const int64_t count = CheckedCount(ds.get(), key, e.shape, 8);
    Hid ftype(H5Dget_type(ds.get()), H5Tclose);
    switch (H5Tget_class(ftype.get())) {
      case H5T_STRING: {
        e.kind = MetadataEntry::Kind::kString;
        if (!e.shape.empty()) Fail(key, "only scalar strings are supported in metadata");
        if (H5Tis_variable_str(ftype.get()) > 0) {
          Hid mem(H5Tcopy(H5T_C_S1), H5Tclose);
          H5Tset_size(mem.get(), H5T_VARIABLE);
          H5Tset_cset(mem.get(), H5Tget_cset(ftype.get()));
          char* text = nullptr;
          if (H5Dread(ds.get(), mem.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, &text) < 0) {
            Fail(key, "cannot read the string");
          }
          e.text = text != nullptr ? text : "";
          H5free_memory(text);
        } else {
          std::string buf(H5Tget_size(ftype.get()), '\0');
          if (H5Dread(ds.get(), ftype.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()) < 0) {
            Fail(key, "cannot read the string");
          }
          e.text = buf.substr(0, buf.find('\0'));
        }
        break;
      }
      case H5T_INTEGER:
      case H5T_ENUM:
        e.kind = MetadataEntry::Kind::kInteger;
        e.ints.resize(count);
        if (H5Dread(ds.get(), H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, e.ints.data()) < 0) {
          Fail(key, "cannot read the integers");
        }
        break;
      case H5T_FLOAT:
        e.kind = MetadataEntry::Kind::kFloat;
        e.float_type = H5Tget_size(ftype.get()) == 8 ? FloatType::kFloat64 : FloatType::kFloat32;
        e.floats.resize(count);
        if (H5Dread(ds.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT,
                    e.floats.data()) < 0) {
          Fail(key, "cannot read the values");
        }
        break;
      default:
        Fail(key, "dtype " + TypeText(ftype.get()) + " is not supported in metadata");
    }
    return e;
  }

 private:
  std::vector<int64_t> CheckShape(hid_t ds, const ColumnSpec& spec, int64_t rows) const {
    const std::vector<int64_t> dims = Dims(ds);
    std::string expected = rows >= 0 ? std::to_string(rows) : "N";
    expected = spec.rank == 1 ? "(" + expected + ",)" : "(" + expected + ", dim)";
    if (static_cast<int>(dims.size()) != spec.rank) {
      Fail(spec.key, "shape " + ShapeText(dims) + ", expected " + expected);
    }
    if (rows >= 0 && dims[0] != rows) {
      Fail(spec.key, "shape " + ShapeText(dims) + ", expected " + expected +
                         " (the rows of observations)");
    }
    return dims;
  }

  // The number of values of dataset `ds` of shape `dims`, checked before anything is allocated:
  // the product must not overflow, and past 16 MB the file must store at least one byte per
  // 2000 bytes of values (gzip compresses at most about 1000:1). The stored size is the
  // dataset's own claim, so it counts only up to the file's size on disk: a corrupt layout
  // message can claim gigabytes of storage in a 35 KB file (fuzz_hdf5 found one, which made
  // the reader allocate and fill 3 GB of fill values). A corrupt or hostile header that
  // declares terabytes gets a clear error, not an allocation failure.
  int64_t CheckedCount(hid_t ds, const std::string& key, const std::vector<int64_t>& dims,
                       size_t value_bytes) const {
    constexpr int64_t kMaxValues = int64_t{1} << 40;
    int64_t count = 1;
    for (int64_t d : dims) {
      if (d < 0 || (d > 0 && count > kMaxValues / d)) {
        Fail(key, "shape " + ShapeText(dims) + " is too large");
      }
      count *= d;
    }
    const double logical = static_cast<double>(count) * static_cast<double>(value_bytes);
    if (logical > 16.0 * (1 << 20)) {
      const double stored = std::min(static_cast<double>(H5Dget_storage_size(ds)), file_bytes_);
      if (stored * 2000.0 < logical) {
        std::ostringstream what;
        what << "shape " << ShapeText(dims) << " needs " << logical << " bytes of values but the "
             << "file stores only " << stored << " bytes of them (corrupt file?)";
        Fail(key, what.str());
      }
    }
    return count;
  }

  std::string path_;
  Hid file_;
  double file_bytes_ = 0;  // the file's size on disk: no dataset stores more than this
};

}  // namespace

const MetadataEntry* D4rlDataset::FindMetadata(const std::string& name) const {
  for (const MetadataEntry& e : metadata) {
    if (e.name == name) return &e;
  }
  return nullptr;
}

// ---- The content checksum --------------------------------------------------------------------

std::string ContentChecksum(const D4rlDataset& d) {
  XXH64_state_t* state = XXH64_createState();
  if (state == nullptr) throw Error("XXH64_createState failed");
  XXH64_reset(state, 0);
  const auto bytes = [&](const void* p, size_t n) { XXH64_update(state, p, n); };
  const auto value = [&](const auto& v) { bytes(&v, sizeof(v)); };
  const auto vec = [&](const auto& v) {
    value(static_cast<uint64_t>(v.size()));
    if (!v.empty()) bytes(v.data(), v.size() * sizeof(v[0]));
  };
  value(d.rows);
  value(d.obs_dim);
  value(d.act_dim);
  value(d.nq);
  value(d.nv);
  value(static_cast<uint8_t>(d.float_type));
  for (const auto* v : {&d.observations, &d.actions, &d.rewards, &d.next_observations, &d.qpos,
                        &d.qvel, &d.action_log_probs}) {
    vec(*v);
  }
  vec(d.terminals);
  vec(d.timeouts);
  // Metadata as a read returns it: sorted by name, floats rounded to their file type.
  std::vector<const MetadataEntry*> entries;
  for (const MetadataEntry& e : d.metadata) entries.push_back(&e);
  std::sort(entries.begin(), entries.end(),
            [](const MetadataEntry* a, const MetadataEntry* b) { return a->name < b->name; });
  for (const MetadataEntry* e : entries) {
    vec(e->name);
    value(static_cast<uint8_t>(e->kind));
    vec(e->shape);
    vec(e->text);
    vec(e->ints);
    value(static_cast<uint8_t>(e->float_type));
    std::vector<double> floats = e->floats;
    if (e->float_type == FloatType::kFloat32) {
      for (double& f : floats) f = static_cast<float>(f);
    }
    vec(floats);
  }
  const uint64_t h = XXH64_digest(state);
  XXH64_freeState(state);
  char buf[20];
  std::snprintf(buf, sizeof(buf), "%016" PRIx64, h);
  return buf;
}

namespace {

// A file seer wrote must read back to the values it wrote: HDF5 checks no column's bytes.
void VerifyChecksum(const D4rlDataset& d, const std::string& path) {
  if (d.stored_checksum.empty()) return;
  const std::string actual = ContentChecksum(d);
  if (actual != d.stored_checksum) {
    throw Error(path + ": its values do not match the checksum seer wrote with them (" +
                std::string(kChecksumAttribute) + " " + d.stored_checksum + ", read " + actual +
                "): the file is damaged");
  }
}

}  // namespace

// ---- Reading -----------------------------------------------------------------------------------

D4rlDataset ReadD4rlHere(const std::string& path) {
  Reader r(path);
  // A file without D4RL's required keys is not a dataset of this layout at all.
  std::string missing;
  for (const ColumnSpec* spec : {&kObservations, &kActions, &kRewards, &kTerminals, &kTimeouts}) {
    if (!r.HasDataset(spec->key)) missing += (missing.empty() ? "" : ", ") + std::string(spec->key);
  }
  if (!missing.empty()) {
    throw Error(path + ": not a D4RL-layout file: missing key(s) " + missing +
                " (needs observations, actions, rewards, terminals, timeouts)");
  }

  // The required columns; observations fix the rows and the float type.
  D4rlDataset d;
  const auto obs_dims = r.ReadFloats(kObservations, -1, d.observations, &d.float_type);
  d.rows = obs_dims[0];
  d.obs_dim = static_cast<int>(obs_dims[1]);
  d.act_dim = static_cast<int>(r.ReadFloats(kActions, d.rows, d.actions, nullptr)[1]);
  r.ReadFloats(kRewards, d.rows, d.rewards, nullptr);
  r.ReadBools(kTerminals, d.rows, d.terminals);
  r.ReadBools(kTimeouts, d.rows, d.timeouts);

  // The optional ones.
  if (r.HasDataset(kNextObservations.key)) {
    const auto dims = r.ReadFloats(kNextObservations, d.rows, d.next_observations, nullptr);
    if (dims[1] != d.obs_dim) {
      r.Fail(kNextObservations.key, "shape " + ShapeText(dims) + ", expected (" +
                                        std::to_string(d.rows) + ", " + std::to_string(d.obs_dim) +
                                        ") like observations");
    }
  }
  if (r.HasDataset(kQpos.key)) d.nq = static_cast<int>(r.ReadFloats(kQpos, d.rows, d.qpos, nullptr)[1]);
  if (r.HasDataset(kQvel.key)) d.nv = static_cast<int>(r.ReadFloats(kQvel, d.rows, d.qvel, nullptr)[1]);
  if (r.HasDataset(kLogProbs.key)) r.ReadFloats(kLogProbs, d.rows, d.action_log_probs, nullptr);
  d.stored_checksum = r.RootStringAttribute(kChecksumAttribute);
  for (const std::string& name : r.DatasetsUnder("metadata")) {
    d.metadata.push_back(r.ReadMetadata(name));
  }
  VerifyChecksum(d, path);
  return d;
}

void ExpectDimensions(const D4rlDataset& dataset, int obs_dim, int act_dim,
                      const std::string& where, const std::string& task) {
  if (dataset.obs_dim != obs_dim || dataset.act_dim != act_dim) {
    throw Error(where + ": key 'observations'/'actions': the dataset has observations of " +
                std::to_string(dataset.obs_dim) + " and actions of " +
                std::to_string(dataset.act_dim) + " values, task " + task + " has " +
                std::to_string(obs_dim) + " and " + std::to_string(act_dim));
  }
}

// ---- Validation --------------------------------------------------------------------------------

void Validate(const D4rlDataset& d, const std::string& where) {
  auto fail = [&](const std::string& key, const std::string& what) {
    throw Error(where + ": key '" + key + "': " + what);
  };
  if (d.rows < 0 || d.obs_dim < 1 || d.act_dim < 1) {
    throw Error(where + ": needs rows >= 0 and positive observation and action sizes");
  }
  // Bounds that keep every product below int64's range (D4RL: 2M rows, sizes below 400).
  constexpr int64_t kMaxRows = int64_t{1} << 36, kMaxSize = int64_t{1} << 20;
  if (d.rows > kMaxRows || d.obs_dim > kMaxSize || d.act_dim > kMaxSize || d.nq < 0 ||
      d.nq > kMaxSize || d.nv < 0 || d.nv > kMaxSize) {
    throw Error(where + ": rows or column sizes out of range");
  }
  auto floats = [&](const char* key, const std::vector<float>& v, int64_t cols, bool optional) {
    if (optional && v.empty()) return;
    if (static_cast<int64_t>(v.size()) != d.rows * cols) {
      fail(key, std::to_string(v.size()) + " values, expected " + std::to_string(d.rows * cols));
    }
    for (size_t i = 0; i < v.size(); ++i) {
      if (!std::isfinite(v[i])) {
        fail(key, "non-finite value at row " + std::to_string(i / cols));
      }
    }
  };
  auto bools = [&](const char* key, const std::vector<uint8_t>& v) {
    if (static_cast<int64_t>(v.size()) != d.rows) fail(key, "size differs from the rows");
    for (uint8_t b : v) {
      if (b > 1) fail(key, "value " + std::to_string(b) + " is not a bool");
    }
  };
  floats(kObservations.key, d.observations, d.obs_dim, false);
  floats(kActions.key, d.actions, d.act_dim, false);
  floats(kRewards.key, d.rewards, 1, false);
  bools(kTerminals.key, d.terminals);
  bools(kTimeouts.key, d.timeouts);
  floats(kNextObservations.key, d.next_observations, d.obs_dim, true);
  if (!d.qpos.empty() && d.nq < 1) fail(kQpos.key, "nq must be positive");
  if (!d.qvel.empty() && d.nv < 1) fail(kQvel.key, "nv must be positive");
  floats(kQpos.key, d.qpos, d.nq, true);
  floats(kQvel.key, d.qvel, d.nv, true);
  floats(kLogProbs.key, d.action_log_probs, 1, true);
  for (const MetadataEntry& e : d.metadata) {
    int64_t count = 1;
    for (int64_t s : e.shape) {
      if (s < 0 || (s > 0 && count > (int64_t{1} << 40) / s)) {
        fail("metadata/" + e.name, "shape out of range");
      }
      count *= s;
    }
    const std::string key = "metadata/" + e.name;
    if (e.name.empty() || e.name.front() == '/' || e.name.back() == '/') fail(key, "bad name");
    if (e.kind == MetadataEntry::Kind::kString && !e.shape.empty()) fail(key, "strings are scalar");
    if (e.kind == MetadataEntry::Kind::kInteger && static_cast<int64_t>(e.ints.size()) != count) {
      fail(key, "value count differs from the shape");
    }
    if (e.kind == MetadataEntry::Kind::kFloat && static_cast<int64_t>(e.floats.size()) != count) {
      fail(key, "value count differs from the shape");
    }
  }
}

// ---- Writing -----------------------------------------------------------------------------------

namespace {

// An HDF5 file built in memory (core driver, no backing store), written out atomically.
class MemoryWriter {
 public:
  MemoryWriter(std::string path, const WriteOptions& options)
      : path_(std::move(path)), options_(options) {
    SilenceHdf5();
    Hid fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
    H5Pset_fapl_core(fapl.get(), 1 << 20, /*backing_store=*/0);
    file_ = Hid(H5Fcreate(path_.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get()), H5Fclose);
    if (!file_.ok()) Fail("", "cannot create the HDF5 image");
    lcpl_ = Hid(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
    H5Pset_create_intermediate_group(lcpl_.get(), 1);
  }

  [[noreturn]] void Fail(const std::string& key, const std::string& what) const {
    throw Error(path_ + (key.empty() ? "" : ": key '" + key + "'") + ": " + what);
  }

  // A dataset of `dims` with file type `ftype`, written from `data` of memory type `mtype`.
  // `chunked` columns are gzip-compressed in chunks of chunk_rows rows.
  void Put(const std::string& key, const std::vector<int64_t>& dims, hid_t ftype, hid_t mtype,
           const void* data, bool chunked) {
    std::vector<hsize_t> hdims(dims.begin(), dims.end());
    Hid space(dims.empty() ? H5Screate(H5S_SCALAR)
                           : H5Screate_simple(static_cast<int>(hdims.size()), hdims.data(), nullptr),
              H5Sclose);
    // No creation times in object headers, so that the same data gives the same bytes.
    Hid dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
    H5Pset_obj_track_times(dcpl.get(), 0);
    for (size_t slash = key.find('/'); slash != std::string::npos; slash = key.find('/', slash + 1)) {
      const std::string group = key.substr(0, slash);
      if (H5Lexists(file_.get(), group.c_str(), H5P_DEFAULT) > 0) continue;
      Hid gcpl(H5Pcreate(H5P_GROUP_CREATE), H5Pclose);
      H5Pset_obj_track_times(gcpl.get(), 0);
      Hid g(H5Gcreate2(file_.get(), group.c_str(), H5P_DEFAULT, gcpl.get(), H5P_DEFAULT), H5Gclose);
      if (!g.ok()) Fail(key, "cannot create the group '" + group + "'");
    }
    if (chunked && options_.gzip_level > 0 && !dims.empty() && dims[0] > 0) {
      std::vector<hsize_t> chunk = hdims;
      chunk[0] = std::min<hsize_t>(hdims[0], std::max<int64_t>(1, options_.chunk_rows));
      H5Pset_chunk(dcpl.get(), static_cast<int>(chunk.size()), chunk.data());
      H5Pset_deflate(dcpl.get(), std::min(options_.gzip_level, 9));
    }
    Hid ds(H5Dcreate2(file_.get(), key.c_str(), ftype, space.get(), lcpl_.get(), dcpl.get(),
                      H5P_DEFAULT),
           H5Dclose);
    if (!ds.ok()) Fail(key, "cannot create the dataset");
    int64_t count = 1;
    for (int64_t d : dims) count *= d;
    if (count > 0 && H5Dwrite(ds.get(), mtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0) {
      Fail(key, "cannot write the dataset");
    }
  }

  // A fixed-length string attribute of the root group (h5py reads it as bytes).
  void PutRootAttribute(const char* name, const std::string& text) {
    Hid type(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(type.get(), text.size());
    Hid space(H5Screate(H5S_SCALAR), H5Sclose);
    Hid attr(H5Acreate2(file_.get(), name, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
             H5Aclose);
    if (!attr.ok() || H5Awrite(attr.get(), type.get(), text.data()) < 0) {
      Fail(name, "cannot write the attribute");
    }
  }

  void Finish() {
    if (H5Fflush(file_.get(), H5F_SCOPE_GLOBAL) < 0) Fail("", "cannot flush the HDF5 image");
    const ssize_t size = H5Fget_file_image(file_.get(), nullptr, 0);
    if (size <= 0) Fail("", "cannot get the HDF5 image");
    std::vector<uint8_t> image(size);
    if (H5Fget_file_image(file_.get(), image.data(), image.size()) != size) {
      Fail("", "cannot get the HDF5 image");
    }
    file_ = Hid();
    WriteFileAtomic(path_, image);
  }

 private:
  std::string path_;
  WriteOptions options_;
  Hid file_, lcpl_;
};

}  // namespace

void WriteD4rl(const std::string& path, const D4rlDataset& d, const WriteOptions& options) {
  Validate(d, path);
  MemoryWriter w(path, options);
  const hid_t ffloat = d.float_type == FloatType::kFloat64 ? H5T_IEEE_F64LE : H5T_IEEE_F32LE;

  // numpy bool as h5py stores it: an enum of int8 with FALSE = 0 and TRUE = 1.
  Hid bool_type(H5Tenum_create(H5T_STD_I8LE), H5Tclose);
  for (int8_t v : {int8_t{0}, int8_t{1}}) H5Tenum_insert(bool_type.get(), v ? "TRUE" : "FALSE", &v);

  auto floats = [&](const char* key, const std::vector<float>& v, int cols) {
    if (v.empty() && d.rows > 0) return;
    std::vector<int64_t> dims = {d.rows};
    if (cols > 0) dims.push_back(cols);
    w.Put(key, dims, ffloat, H5T_NATIVE_FLOAT, v.data(), true);
  };
  floats(kObservations.key, d.observations, d.obs_dim);
  floats(kActions.key, d.actions, d.act_dim);
  floats(kRewards.key, d.rewards, 0);
  w.Put(kTerminals.key, {d.rows}, bool_type.get(), bool_type.get(), d.terminals.data(), true);
  w.Put(kTimeouts.key, {d.rows}, bool_type.get(), bool_type.get(), d.timeouts.data(), true);
  if (!d.next_observations.empty()) floats(kNextObservations.key, d.next_observations, d.obs_dim);
  if (!d.qpos.empty()) floats(kQpos.key, d.qpos, d.nq);
  if (!d.qvel.empty()) floats(kQvel.key, d.qvel, d.nv);
  if (!d.action_log_probs.empty()) floats(kLogProbs.key, d.action_log_probs, 0);

  // metadata/*: scalar UTF-8 strings (h5py's str), int64 and float arrays, contiguous.
  Hid string_type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(string_type.get(), H5T_VARIABLE);
  H5Tset_cset(string_type.get(), H5T_CSET_UTF8);
  for (const MetadataEntry& e : d.metadata) {
    const std::string key = "metadata/" + e.name;
    switch (e.kind) {
      case MetadataEntry::Kind::kString: {
        const char* text = e.text.c_str();
        w.Put(key, {}, string_type.get(), string_type.get(), &text, false);
        break;
      }
      case MetadataEntry::Kind::kInteger:
        w.Put(key, e.shape, H5T_STD_I64LE, H5T_NATIVE_INT64, e.ints.data(), false);
        break;
      case MetadataEntry::Kind::kFloat:
        w.Put(key, e.shape, e.float_type == FloatType::kFloat64 ? H5T_IEEE_F64LE : H5T_IEEE_F32LE,
              H5T_NATIVE_DOUBLE, e.floats.data(), false);
        break;
    }
  }
  w.PutRootAttribute(kChecksumAttribute, ContentChecksum(d));
  w.Finish();
}

// ---- Views -------------------------------------------------------------------------------------

TransitionStore QLearningView(const D4rlDataset& d) {
  TransitionStore s;
  s.obs_dim = d.obs_dim;
  s.act_dim = d.act_dim;
  // Rows kept: i < N - 1 without a timeout.
  for (int64_t i = 0; i + 1 < d.rows; ++i) {
    if (!d.timeouts[i]) s.source_row.push_back(i);
  }
  s.size = static_cast<int64_t>(s.source_row.size());
  s.values.resize(s.size * s.stride());
  for (int64_t t = 0; t < s.size; ++t) {
    const int64_t i = s.source_row[t];
    float* out = s.values.data() + t * s.stride();
    out = std::copy_n(d.observations.data() + i * d.obs_dim, d.obs_dim, out);
    out = std::copy_n(d.actions.data() + i * d.act_dim, d.act_dim, out);
    *out++ = d.rewards[i];
    out = std::copy_n(d.observations.data() + (i + 1) * d.obs_dim, d.obs_dim, out);
    *out = d.terminals[i] ? 1.0f : 0.0f;
  }
  return s;
}

std::vector<Trajectory> SplitTrajectories(const D4rlDataset& d) {
  std::vector<Trajectory> out;
  Trajectory t;
  for (int64_t i = 0; i < d.rows; ++i) {
    t.total_return += d.rewards[i];
    const bool last = i + 1 == d.rows;
    if (d.terminals[i] || d.timeouts[i] || last) {
      t.end = i + 1;
      t.terminated = d.terminals[i];
      t.timed_out = d.timeouts[i];
      out.push_back(t);
      t = Trajectory{.begin = i + 1};
    }
  }
  return out;
}

// ---- Info --------------------------------------------------------------------------------------

std::string DatasetInfoHere(const std::string& path) {
  std::ostringstream out;
  out << "file: " << path << "\n";
  {
    // Every key with its shape and dtype, straight from the file.
    Reader r(path);
    out << "keys:\n";
    for (const std::string& key : r.DatasetsUnder("/")) {
      Hid ds = r.Open(key);
      Hid type(H5Dget_type(ds.get()), H5Tclose);
      out << "  " << key << "  " << ShapeText(Reader::Dims(ds.get())) << "  "
          << TypeText(type.get()) << "\n";
    }
  }
  // Then the dataset as seer reads it.
  const D4rlDataset d = ReadD4rlHere(path);
  const TransitionStore q = QLearningView(d);
  const std::vector<Trajectory> trajectories = SplitTrajectories(d);
  int64_t terminals = 0, timeouts = 0;
  for (int64_t i = 0; i < d.rows; ++i) {
    terminals += d.terminals[i];
    timeouts += d.timeouts[i];
  }
  out << "rows: " << d.rows << " (observation " << d.obs_dim << ", action " << d.act_dim << ", "
      << (d.float_type == FloatType::kFloat64 ? "float64" : "float32") << ")\n";
  out << "content checksum: "
      << (d.stored_checksum.empty() ? std::string("none (not written by seer)")
                                    : d.stored_checksum + " (seer_content_xxh64, verified)")
      << "\n";
  out << "qlearning transitions: " << q.size << "\n";
  out << "trajectories: " << trajectories.size() << "\n";
  out << "terminals: " << terminals << "\n";
  out << "timeouts: " << timeouts << "\n";
  if (!trajectories.empty()) {
    std::vector<double> returns;
    for (const Trajectory& t : trajectories) returns.push_back(t.total_return);
    std::sort(returns.begin(), returns.end());
    // numpy's median: the mean of the two middle values when the count is even.
    const size_t n = returns.size();
    const double median = n % 2 ? returns[n / 2] : 0.5 * (returns[n / 2 - 1] + returns[n / 2]);
    out << "return: min " << returns.front() << ", median " << median << ", max "
        << returns.back() << "\n";
  }
  return out.str();
}

// ---- Reading in a child process ------------------------------------------------------------
//
// libhdf5 1.10.8 (Debian's) has memory-safety bugs on corrupt files: fuzz_hdf5 found a heap
// overflow in H5T_copy while H5Oopen decodes a damaged datatype message (docs/reliability.md).
// seer cannot fix the library, so a file is decoded in a forked child, which reads it with
// libhdf5, checks it as above, and sends the result back through a pipe. A crash there is a
// seer::Error naming the file; libhdf5 never decodes a file in the caller's own memory. Costs a
// fork and one pass of the data through a pipe (bench/data_bench.cc: +0.5 s per 1M rows).
//
// The child also runs under a deadline and a memory limit (ReaderLimits): fuzz_hdf5 found a
// 35 KB file on which libhdf5 allocates and fills 3 GB while it reads one variable-length
// string (a corrupt global heap), which takes 3 to 7 s, and longer under the sanitizers. No
// check of seer's can see that before the library reads it; the limit makes the allocation
// fail at once, and the deadline covers a library that loops (or a path that never answers,
// such as a FIFO).

namespace {

// Waits until `fd` is readable or the deadline passes; false on the deadline.
bool WaitReadable(int fd, std::chrono::steady_clock::time_point deadline) {
  while (true) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) return false;
    pollfd p{.fd = fd, .events = POLLIN, .revents = 0};
    const int k = ::poll(&p, 1, static_cast<int>(std::min<int64_t>(left.count(), 1 << 30)));
    if (k > 0) return true;
    if (k < 0 && errno != EINTR) return true;  // let the read report it
  }
}

// The child's side of the pipe: every value and vector written straight from memory.
class PipeWriter {
 public:
  explicit PipeWriter(int fd) : fd_(fd) {}
  void Bytes(const void* data, size_t n) {
    const auto* p = static_cast<const uint8_t*>(data);
    while (n > 0) {
      const ssize_t k = ::write(fd_, p, n);
      if (k < 0 && errno == EINTR) continue;
      if (k <= 0) _exit(3);  // the parent is gone: nothing left to tell
      p += k;
      n -= static_cast<size_t>(k);
    }
  }
  template <typename T>
  void Put(const T& v) {
    Bytes(&v, sizeof(T));
  }
  template <typename T>
  void Vector(const std::vector<T>& v) {
    Put<uint64_t>(v.size());
    if (!v.empty()) Bytes(v.data(), v.size() * sizeof(T));
  }
  void String(const std::string& s) {
    Put<uint64_t>(s.size());
    Bytes(s.data(), s.size());
  }

 private:
  int fd_;
};

// The parent's side: reads straight into the vectors; anything short or out of range is the
// child's failure (it crashed mid-way, or sent garbage), reported by InChild.
class PipeReader {
 public:
  PipeReader(int fd, std::chrono::steady_clock::time_point deadline)
      : fd_(fd), deadline_(deadline) {}
  struct Short {};  // thrown when the pipe ends early
  struct Late {};   // thrown when the deadline passes first
  void Bytes(void* data, size_t n) {
    auto* p = static_cast<uint8_t*>(data);
    while (n > 0) {
      if (!WaitReadable(fd_, deadline_)) throw Late{};
      const ssize_t k = ::read(fd_, p, n);
      if (k < 0 && errno == EINTR) continue;
      if (k <= 0) throw Short{};
      p += k;
      n -= static_cast<size_t>(k);
    }
  }
  template <typename T>
  T Get() {
    T v;
    Bytes(&v, sizeof(T));
    return v;
  }
  template <typename T>
  std::vector<T> Vector() {
    const auto n = Get<uint64_t>();
    if (n > (uint64_t{1} << 36)) throw Short{};
    std::vector<T> v(n);
    if (n > 0) Bytes(v.data(), n * sizeof(T));
    return v;
  }
  std::string String() {
    const auto n = Get<uint64_t>();
    if (n > (uint64_t{1} << 30)) throw Short{};
    std::string s(n, '\0');
    if (n > 0) Bytes(s.data(), n);
    return s;
  }
  bool AtEnd() {
    uint8_t b;
    while (true) {
      if (!WaitReadable(fd_, deadline_)) throw Late{};
      const ssize_t k = ::read(fd_, &b, 1);
      if (k < 0 && errno == EINTR) continue;
      return k == 0;
    }
  }

 private:
  int fd_;
  std::chrono::steady_clock::time_point deadline_;
};

void PutDataset(PipeWriter& w, const D4rlDataset& d) {
  w.Put<int64_t>(d.rows);
  w.Put<int32_t>(d.obs_dim);
  w.Put<int32_t>(d.act_dim);
  w.Put<uint8_t>(d.float_type == FloatType::kFloat64);
  w.Vector(d.observations);
  w.Vector(d.actions);
  w.Vector(d.rewards);
  w.Vector(d.terminals);
  w.Vector(d.timeouts);
  w.Vector(d.next_observations);
  w.Put<int32_t>(d.nq);
  w.Put<int32_t>(d.nv);
  w.Vector(d.qpos);
  w.Vector(d.qvel);
  w.Vector(d.action_log_probs);
  w.Put<uint64_t>(d.metadata.size());
  for (const MetadataEntry& e : d.metadata) {
    w.String(e.name);
    w.Put<uint8_t>(static_cast<uint8_t>(e.kind));
    w.Vector(e.shape);
    w.String(e.text);
    w.Vector(e.ints);
    w.Vector(e.floats);
    w.Put<uint8_t>(e.float_type == FloatType::kFloat64);
  }
  w.String(d.stored_checksum);
}

D4rlDataset GetDataset(PipeReader& r) {
  D4rlDataset d;
  d.rows = r.Get<int64_t>();
  d.obs_dim = r.Get<int32_t>();
  d.act_dim = r.Get<int32_t>();
  d.float_type = r.Get<uint8_t>() == 1 ? FloatType::kFloat64 : FloatType::kFloat32;
  d.observations = r.Vector<float>();
  d.actions = r.Vector<float>();
  d.rewards = r.Vector<float>();
  d.terminals = r.Vector<uint8_t>();
  d.timeouts = r.Vector<uint8_t>();
  d.next_observations = r.Vector<float>();
  d.nq = r.Get<int32_t>();
  d.nv = r.Get<int32_t>();
  d.qpos = r.Vector<float>();
  d.qvel = r.Vector<float>();
  d.action_log_probs = r.Vector<float>();
  const auto n = r.Get<uint64_t>();
  if (n > 100000) throw PipeReader::Short{};
  for (uint64_t i = 0; i < n; ++i) {
    MetadataEntry e;
    e.name = r.String();
    const auto kind = r.Get<uint8_t>();
    if (kind > static_cast<uint8_t>(MetadataEntry::Kind::kFloat)) throw PipeReader::Short{};
    e.kind = static_cast<MetadataEntry::Kind>(kind);
    e.shape = r.Vector<int64_t>();
    e.text = r.String();
    e.ints = r.Vector<int64_t>();
    e.floats = r.Vector<double>();
    e.float_type = r.Get<uint8_t>() == 1 ? FloatType::kFloat64 : FloatType::kFloat32;
    d.metadata.push_back(std::move(e));
  }
  d.stored_checksum = r.String();
  return d;
}

// Runs `work` in a forked child, which streams its result (`send`) through a pipe, and returns
// what `receive` makes of it in the parent. Message: one status byte (0 result, 1 error text),
// then the payload. A seer::Error of the child is rethrown here; its crash, an early end of the
// pipe or trailing bytes are errors naming `path`.
// The data memory this process maps now (VmData of /proc/self/status), in bytes; 0 when unknown.
int64_t DataMemoryNow() {
  std::FILE* f = std::fopen("/proc/self/status", "r");
  if (f == nullptr) return 0;
  char line[256];
  long long kb = 0;
  while (std::fgets(line, sizeof line, f) != nullptr) {
    if (std::sscanf(line, "VmData: %lld kB", &kb) == 1) break;
  }
  std::fclose(f);
  return static_cast<int64_t>(kb) * 1024;
}

template <typename Result>
Result InChild(const std::string& path, const ReaderLimits& limits,
               const std::function<void(PipeWriter&)>& send,
               const std::function<Result(PipeReader&)>& receive) {
  // Measured before the fork, so that the child's limit counts only what it allocates itself.
  const int64_t data_now = DataMemoryNow();
  const auto deadline =
      std::chrono::steady_clock::now() +
      std::chrono::duration_cast<std::chrono::steady_clock::duration>(
          std::chrono::duration<double>(limits.seconds));
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) throw Error(path + ": cannot create a pipe to read the file");
  ::fcntl(fds[0], F_SETPIPE_SZ, 1 << 20);  // fewer wake-ups for large datasets
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    throw Error(path + ": cannot fork to read the file");
  }
  if (pid == 0) {
    ::close(fds[0]);
    if (data_now > 0 && limits.memory_bytes > 0) {
      const rlim_t cap = static_cast<rlim_t>(data_now + limits.memory_bytes);
      rlimit r{};
      if (::getrlimit(RLIMIT_DATA, &r) == 0 && (r.rlim_max == RLIM_INFINITY || cap < r.rlim_max)) {
        r.rlim_cur = cap;
        ::setrlimit(RLIMIT_DATA, &r);
      }
    }
    PipeWriter w(fds[1]);
    // The result is computed whole before anything is sent, so an error replaces it cleanly.
    try {
      send(w);
    } catch (const std::bad_alloc&) {
      w.Put<uint8_t>(1);
      w.String(path + ": reading the file needed more than " +
               std::to_string(limits.memory_bytes >> 20) +
               " MiB of memory, the reader's limit for a file of this size (corrupt file?)");
    } catch (const Error& e) {
      w.Put<uint8_t>(1);
      w.String(e.what());
    } catch (const std::exception& e) {
      w.Put<uint8_t>(1);
      w.String(path + ": " + e.what() + " (reading the file)");
    }
    ::close(fds[1]);
    _exit(0);  // no atexit handlers, no destructors of the parent's objects
  }
  ::close(fds[1]);
  std::optional<Result> result;
  std::string child_error;
  bool short_read = false;
  bool too_late = false;
  try {
    PipeReader r(fds[0], deadline);
    const auto status = r.Get<uint8_t>();
    if (status == 0) {
      result = receive(r);
      short_read = !r.AtEnd();
    } else if (status == 1) {
      child_error = r.String();
    } else {
      short_read = true;
    }
  } catch (const PipeReader::Short&) {
    short_read = true;
  } catch (const PipeReader::Late&) {
    too_late = true;
    ::kill(pid, SIGKILL);
  }
  ::close(fds[0]);
  int wstatus = 0;
  while (::waitpid(pid, &wstatus, 0) < 0 && errno == EINTR) {
  }
  if (too_late) {
    std::ostringstream what;
    what << path << ": reading the file did not finish within " << limits.seconds
         << " s (corrupt file, or not a regular file?); stopped";
    throw Error(what.str());
  }
  if (WIFSIGNALED(wstatus)) {
    throw Error(path + ": the HDF5 library crashed reading this file (signal " +
                std::to_string(WTERMSIG(wstatus)) + "): it is corrupt or not a D4RL file");
  }
  if (!WIFEXITED(wstatus) || WEXITSTATUS(wstatus) != 0 || short_read) {
    throw Error(path + ": reading the file failed (its reader exited with status " +
                std::to_string(WIFEXITED(wstatus) ? WEXITSTATUS(wstatus) : -1) +
                (short_read ? ", its result incomplete)" : ")"));
  }
  if (!child_error.empty()) throw Error(child_error);
  return std::move(*result);
}

}  // namespace

D4rlDataset ReadD4rlInProcess(const std::string& path) { return ReadD4rlHere(path); }

ReaderLimits DefaultReaderLimits(const std::string& path) {
  std::error_code ec;
  const auto bytes = std::filesystem::file_size(path, ec);
  const double size = ec ? 0.0 : static_cast<double>(bytes);
  return {.seconds = 60.0 + size / (4 << 20),
          .memory_bytes = (int64_t{512} << 20) + 64 * static_cast<int64_t>(size)};
}

namespace {
ReaderLimits Complete(const std::string& path, ReaderLimits limits) {
  const ReaderLimits d = DefaultReaderLimits(path);
  if (limits.seconds <= 0) limits.seconds = d.seconds;
  if (limits.memory_bytes <= 0) limits.memory_bytes = d.memory_bytes;
  return limits;
}
}  // namespace

D4rlDataset ReadD4rl(const std::string& path, ReaderLimits limits) {
  // Quick refusals need no child.
  if (!std::filesystem::exists(path)) throw Error(path + ": no such file");
  D4rlDataset d = InChild<D4rlDataset>(
      path, Complete(path, limits),
      [&](PipeWriter& w) {
        const D4rlDataset read = ReadD4rlHere(path);
        w.Put<uint8_t>(0);
        PutDataset(w, read);
      },
      [](PipeReader& r) { return GetDataset(r); });
  // The child checked it; checked again here, so that nothing it sent is taken on trust.
  Validate(d, path);
  VerifyChecksum(d, path);
  return d;
}

std::string DatasetInfo(const std::string& path, ReaderLimits limits) {
  if (!std::filesystem::exists(path)) throw Error(path + ": no such file");
  return InChild<std::string>(
      path, Complete(path, limits),
      [&](PipeWriter& w) {
        const std::string text = DatasetInfoHere(path);
        w.Put<uint8_t>(0);
        w.String(text);
      },
      [](PipeReader& r) { return r.String(); });
}

}  // namespace seer::data
