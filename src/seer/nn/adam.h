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

// Drops the gradients of `optimizer`'s parameters (libtorch 1.13's zero_grad() zeroes them
// instead: a pass over every parameter, and the next backward adds into the zeros). The next
// backward's gradient is then taken as it is, the same values as 0 + g. Only for an update whose
// loss reaches every parameter: Adam skips a parameter without a gradient, where a zeroed one
// would still take a step.
void DropGradients(torch::optim::Optimizer& optimizer);

}  // namespace seer
