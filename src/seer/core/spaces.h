// Observation and action spaces: Discrete(n) and Box(low, high, shape).
//
// A Box may store its values as float32 or as uint8. A uint8 Box stores byte b for element i and
// means low[i] + (high[i] - low[i]) * b / 255 (images: low 0, high 1, so b / 255). Buffers keep the
// bytes and scale them on use.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <variant>
#include <vector>

namespace seer {

enum class DType { kFloat32, kUint8 };

const char* DTypeName(DType d);

class Discrete {
 public:
  explicit Discrete(int64_t n);
  int64_t n() const { return n_; }
  bool Contains(int64_t a) const { return a >= 0 && a < n_; }
  std::string ToString() const;

 private:
  int64_t n_;
};

class Box {
 public:
  // low and high have one value per element, or one value for all elements.
  Box(std::vector<float> low, std::vector<float> high, std::vector<int64_t> shape,
      DType dtype = DType::kFloat32);
  // Scalar bounds for every element.
  Box(float low, float high, std::vector<int64_t> shape, DType dtype = DType::kFloat32);

  const std::vector<int64_t>& shape() const { return shape_; }
  int64_t size() const { return size_; }
  DType dtype() const { return dtype_; }
  float low(int64_t i) const { return low_[i]; }
  float high(int64_t i) const { return high_[i]; }
  const std::vector<float>& low() const { return low_; }
  const std::vector<float>& high() const { return high_; }

  // True when every value is finite and inside [low, high].
  bool Contains(std::span<const float> x) const;
  // Value of stored byte b at element i (uint8 boxes).
  float Decode(int64_t i, uint8_t b) const {
    return low_[i] + (high_[i] - low_[i]) * (static_cast<float>(b) * (1.0f / 255.0f));
  }
  std::string ToString() const;

 private:
  std::vector<float> low_, high_;
  std::vector<int64_t> shape_;
  int64_t size_ = 0;
  DType dtype_;
};

using Space = std::variant<Discrete, Box>;

std::string SpaceToString(const Space& s);

}  // namespace seer
