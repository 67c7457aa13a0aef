// A preference label between two segments σ1 (first) and σ2 (second).
#pragma once

#include <cstdint>

namespace seer {

enum class Label : uint8_t {
  kFirst = 0,   // σ1 ≻ σ2
  kSecond = 1,  // σ2 ≻ σ1
  kEqual = 2,   // equally preferable: target (0.5, 0.5)
  kSkip = 3,    // no answer: counted, never stored
};

const char* LabelName(Label l);

}  // namespace seer
