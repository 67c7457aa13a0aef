// Adam with libtorch 1.13's update, state and checkpoint format (a torch::optim::Adam: save,
// load and the options are the base class's), each parameter updated in one pass over its
// elements instead of eight tensor ops with three temporaries. Bit-identical to
// torch::optim::Adam: the pass rounds as torch's AVX2 kernels do (adam_kernel.h), a self-check
// at first use compares it with torch's own ops on this CPU and falls back to them if a single
// bit differs, and so do parameters it does not cover (not float32 or not contiguous, weight
// decay, AMSGrad). Test: adam_test.cc.
#pragma once

#include <torch/torch.h>

namespace seer {

class FusedAdam : public torch::optim::Adam {
 public:
  using torch::optim::Adam::Adam;
  torch::Tensor step(LossClosure closure = nullptr) override;
};

// Whether the one-pass update runs on this CPU (AVX2 + FMA and the self-check passed).
bool FusedAdamActive();

}  // namespace seer
