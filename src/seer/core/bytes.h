// Little binary writer/reader used for env states and checkpoint entries.
//
// Values are written in the machine's byte order (checkpoints are for the same machine type);
// the reader checks every length and throws seer::Error naming what it was reading when the
// data is truncated, so a corrupt file never yields a half-restored object.
#pragma once

#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

#include "seer/core/error.h"

namespace seer {

class ByteWriter {
 public:
  template <typename T>
  void Put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto* p = reinterpret_cast<const uint8_t*>(&v);
    buf_.insert(buf_.end(), p, p + sizeof(T));
  }
  template <typename T>
  void PutVector(const std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    Put<uint64_t>(v.size());
    const auto* p = reinterpret_cast<const uint8_t*>(v.data());
    buf_.insert(buf_.end(), p, p + sizeof(T) * v.size());
  }
  void PutString(const std::string& s) {
    Put<uint64_t>(s.size());
    buf_.insert(buf_.end(), s.begin(), s.end());
  }
  std::vector<uint8_t>& bytes() { return buf_; }
  std::vector<uint8_t> Take() { return std::move(buf_); }

 private:
  std::vector<uint8_t> buf_;
};

class ByteReader {
 public:
  ByteReader(std::span<const uint8_t> data, std::string what)
      : data_(data), what_(std::move(what)) {}

  template <typename T>
  T Get() {
    static_assert(std::is_trivially_copyable_v<T>);
    if constexpr (std::is_same_v<T, bool>) {
      // A byte other than 0 or 1 is no bool: copying it into one would be undefined.
      const auto b = Get<uint8_t>();
      if (b > 1) Fail();
      return b == 1;
    }
    Need(sizeof(T));
    T v;
    std::memcpy(&v, data_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  template <typename T>
  std::vector<T> GetVector() {
    const uint64_t n = Get<uint64_t>();
    if (n > (data_.size() - pos_) / sizeof(T)) Fail();
    std::vector<T> v(n);
    if (n > 0) std::memcpy(v.data(), data_.data() + pos_, n * sizeof(T));  // not with nullptr
    pos_ += n * sizeof(T);
    return v;
  }
  std::string GetString() {
    const uint64_t n = Get<uint64_t>();
    Need(n);
    std::string s(reinterpret_cast<const char*>(data_.data() + pos_), n);
    pos_ += n;
    return s;
  }
  // The next n bytes, without copying.
  std::span<const uint8_t> GetSpan(uint64_t n) {
    Need(n);
    auto s = data_.subspan(pos_, n);
    pos_ += n;
    return s;
  }
  bool AtEnd() const { return pos_ == data_.size(); }
  // Throws unless every byte was consumed.
  void ExpectEnd() const {
    if (!AtEnd()) throw Error(what_ + ": " + std::to_string(data_.size() - pos_) + " unexpected trailing bytes");
  }

 private:
  void Need(size_t n) const {
    if (n > data_.size() - pos_) Fail();
  }
  [[noreturn]] void Fail() const { throw Error(what_ + ": data is truncated or corrupt"); }

  std::span<const uint8_t> data_;
  std::string what_;
  size_t pos_ = 0;
};

}  // namespace seer
