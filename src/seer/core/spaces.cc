#include "seer/core/spaces.h"

#include <cmath>
#include <sstream>

#include "seer/core/error.h"

namespace seer {

const char* DTypeName(DType d) { return d == DType::kFloat32 ? "float32" : "uint8"; }

Discrete::Discrete(int64_t n) : n_(n) {
  if (n < 1) throw Error("Discrete(n): n must be >= 1, got " + std::to_string(n));
}

std::string Discrete::ToString() const { return "Discrete(" + std::to_string(n_) + ")"; }

static std::vector<float> Expand(std::vector<float> v, int64_t size, const char* what) {
  if (static_cast<int64_t>(v.size()) == size) return v;
  if (v.size() == 1) return std::vector<float>(size, v[0]);
  std::ostringstream m;
  m << "Box: " << what << " has " << v.size() << " values, expected 1 or " << size;
  throw Error(m.str());
}

Box::Box(std::vector<float> low, std::vector<float> high, std::vector<int64_t> shape, DType dtype)
    : shape_(std::move(shape)), dtype_(dtype) {
  if (shape_.empty()) throw Error("Box: shape must have at least one dimension");
  size_ = 1;
  for (int64_t d : shape_) {
    if (d < 1) throw Error("Box: every dimension must be >= 1, got " + std::to_string(d));
    size_ *= d;
  }
  low_ = Expand(std::move(low), size_, "low");
  high_ = Expand(std::move(high), size_, "high");
  for (int64_t i = 0; i < size_; ++i) {
    if (std::isnan(low_[i]) || std::isnan(high_[i]) || low_[i] > high_[i]) {
      std::ostringstream m;
      m << "Box: element " << i << " has low " << low_[i] << " > high " << high_[i];
      throw Error(m.str());
    }
    if (dtype_ == DType::kUint8 && !(std::isfinite(low_[i]) && std::isfinite(high_[i]))) {
      throw Error("Box: a uint8 box needs finite bounds");
    }
  }
}

Box::Box(float low, float high, std::vector<int64_t> shape, DType dtype)
    : Box(std::vector<float>{low}, std::vector<float>{high}, std::move(shape), dtype) {}

bool Box::Contains(std::span<const float> x) const {
  if (static_cast<int64_t>(x.size()) != size_) return false;
  for (int64_t i = 0; i < size_; ++i) {
    if (!std::isfinite(x[i]) || x[i] < low_[i] || x[i] > high_[i]) return false;
  }
  return true;
}

std::string Box::ToString() const {
  std::ostringstream m;
  bool uniform = true;
  for (int64_t i = 1; i < size_; ++i) uniform &= low_[i] == low_[0] && high_[i] == high_[0];
  m << "Box(";
  if (uniform) m << low_[0] << ", " << high_[0] << ", ";
  m << "(";
  for (size_t i = 0; i < shape_.size(); ++i) m << (i ? ", " : "") << shape_[i];
  m << (shape_.size() == 1 ? ",)" : ")") << ", " << DTypeName(dtype_) << ")";
  return m.str();
}

std::string SpaceToString(const Space& s) {
  return std::visit([](const auto& x) { return x.ToString(); }, s);
}

}  // namespace seer
