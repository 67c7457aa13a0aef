// Errors and checks shared by every part of seer.
//
// seer reports bad input (a config key, a file, a flag) with seer::Error, whose message names
// what was wrong and where. SEER_CHECK is for internal invariants; it also throws, so that a
// command-line run prints one clear line and exits non-zero instead of aborting.
#pragma once

#include <sstream>
#include <stdexcept>
#include <string>

namespace seer {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& what) : std::runtime_error(what) {}
};

namespace internal {
// Builds a message with operator<< and throws it as seer::Error when destroyed.
class ErrorBuilder {
 public:
  ErrorBuilder(const char* file, int line, const char* cond) {
    stream_ << file << ":" << line << ": check failed: " << cond << ". ";
  }
  template <typename T>
  ErrorBuilder& operator<<(const T& v) {
    stream_ << v;
    return *this;
  }
  [[noreturn]] void Throw() { throw Error(stream_.str()); }

 private:
  std::ostringstream stream_;
};
struct Thrower {
  [[noreturn]] void operator&(ErrorBuilder& b) { b.Throw(); }
};
}  // namespace internal

}  // namespace seer

// SEER_CHECK(cond) << "context"; throws seer::Error when cond is false.
#define SEER_CHECK(cond)                         \
  if (cond) {                                    \
  } else                                         \
    ::seer::internal::Thrower() &                \
        ::seer::internal::ErrorBuilder(__FILE__, __LINE__, #cond)
