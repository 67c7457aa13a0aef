#include "seer/nn/adam.h"

#include <gtest/gtest.h>

#include <sstream>

#include "seer/nn/init.h"
#include "seer/nn/runtime.h"

namespace seer {
namespace {

// Parameters of the shapes the agents have (a first layer, biases, an output of one, a tail
// shorter than a vector) plus one that is not contiguous (torch's path).
std::vector<torch::Tensor> Params(uint64_t seed) {
  const auto gen = at::detail::createCPUGenerator(seed);
  std::vector<torch::Tensor> ps;
  for (const auto& shape : std::vector<std::vector<int64_t>>{{256, 23}, {256}, {1, 256}, {1}, {7}, {12, 256}}) {
    ps.push_back(torch::randn(shape, gen).requires_grad_(true));
  }
  ps.push_back(torch::randn({5, 8}, gen).t().detach().requires_grad_(true));
  return ps;
}

void SetGrads(std::vector<torch::Tensor>& ps, at::Generator& gen, int t) {
  for (auto& p : ps) p.mutable_grad() = torch::randn(p.sizes(), gen).mul_(0.01 * (t % 5 + 1)).as_strided(p.sizes(), p.strides());
}

// FusedAdam against torch::optim::Adam: the same parameters, gradients and options for `steps`
// steps; every bit of every parameter and moment equal.
void ExpectSameAsTorch(const torch::optim::AdamOptions& options, int steps) {
  auto a = Params(1), b = Params(1);
  FusedAdam fused(a, options);
  torch::optim::Adam reference(b, options);
  auto ga = at::detail::createCPUGenerator(2), gb = at::detail::createCPUGenerator(2);
  for (int t = 1; t <= steps; ++t) {
    SetGrads(a, ga, t);
    SetGrads(b, gb, t);
    fused.step();
    reference.step();
  }
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_TRUE(torch::equal(a[i], b[i])) << "parameter " << i;
  }
}

TEST(FusedAdam, OnePassRunsOnThisMachine) { EXPECT_TRUE(FusedAdamActive()); }

TEST(FusedAdam, BitIdenticalToTorchAdam) {
  ExpectSameAsTorch(torch::optim::AdamOptions(5e-4).betas({0.9, 0.999}), 500);
  ExpectSameAsTorch(torch::optim::AdamOptions(1e-4).betas({0.5, 0.9}).eps(1e-6), 200);
}

TEST(FusedAdam, WeightDecayAndAmsgradFallBackToTorchsOps) {
  ExpectSameAsTorch(torch::optim::AdamOptions(5e-4).weight_decay(0.01), 50);
  ExpectSameAsTorch(torch::optim::AdamOptions(5e-4).amsgrad(true), 50);
}

// The state is torch::optim::Adam's: saved from one, loaded into the other, both go on alike.
TEST(FusedAdam, StateIsTorchAdamsFormat) {
  auto a = Params(3), b = Params(3);
  const auto options = torch::optim::AdamOptions(3e-4);
  FusedAdam fused(a, options);
  auto gen = at::detail::createCPUGenerator(4);
  for (int t = 1; t <= 20; ++t) SetGrads(a, gen, t), fused.step();
  torch::serialize::OutputArchive out;
  fused.save(out);
  std::ostringstream bytes;
  out.save_to(bytes);
  {
    torch::NoGradGuard ng;
    for (size_t i = 0; i < a.size(); ++i) b[i].copy_(a[i]);
  }
  torch::optim::Adam reference(b, options);
  torch::serialize::InputArchive in;
  std::istringstream is(bytes.str());
  in.load_from(is);
  reference.load(in);
  auto ga = at::detail::createCPUGenerator(5), gb = at::detail::createCPUGenerator(5);
  for (int t = 21; t <= 40; ++t) {
    SetGrads(a, ga, t), fused.step();
    SetGrads(b, gb, t), reference.step();
  }
  for (size_t i = 0; i < a.size(); ++i) EXPECT_TRUE(torch::equal(a[i], b[i])) << "parameter " << i;
}

// Dropping the gradients instead of zeroing them: the next backward's gradient is taken as it is,
// and the parameters after 20 steps are the zeroing run's, bit for bit.
TEST(FusedAdam, DroppedGradientsStepAsZeroedOnes) {
  SetThreads(1);  // as training runs by default (two threads are not run-to-run identical here)
  torch::Tensor final[2];
  for (int drop = 0; drop < 2; ++drop) {
    torch::manual_seed(5);
    auto w = torch::randn({64, 23}).requires_grad_(true);
    auto b = torch::randn({64}).requires_grad_(true);
    FusedAdam opt({w, b}, torch::optim::AdamOptions(1e-3));
    for (int step = 0; step < 20; ++step) {
      const auto x = torch::randn({256, 23});
      const auto loss = torch::relu(torch::addmm(b, x, w.t())).pow(2).mean();
      if (drop) {
        DropGradients(opt);
        EXPECT_FALSE(w.grad().defined());
      } else {
        opt.zero_grad();
      }
      loss.backward();
      opt.step();
    }
    final[drop] = torch::cat({w.detach().flatten(), b.detach()});
  }
  EXPECT_TRUE(torch::equal(final[0], final[1]));
}

// The one-pass soft target update gives torch's mul_(1 − τ).add_(source, τ) bit for bit, on the
// parameter shapes above (the non-contiguous one takes torch's ops), over 50 updates.
TEST(SoftUpdate, OnePassBitIdenticalToTorchsOps) {
  EXPECT_TRUE(FusedSoftUpdateActive());
  torch::nn::ParameterDict source, fused, reference;
  const auto s = Params(21), t = Params(22);
  for (size_t i = 0; i < s.size(); ++i) {
    source->insert("p" + std::to_string(i), s[i].detach().clone());
    fused->insert("p" + std::to_string(i), t[i].detach().clone());
    reference->insert("p" + std::to_string(i), t[i].detach().clone());
  }
  torch::NoGradGuard no_grad;
  for (int k = 0; k < 50; ++k) {
    SoftUpdate(*fused, *source, 0.005);
    auto r = reference->values();
    const auto src = source->values();
    for (size_t i = 0; i < r.size(); ++i) r[i].mul_(1.0 - 0.005).add_(src[i], 0.005);
  }
  const auto f = fused->values(), r = reference->values();
  for (size_t i = 0; i < f.size(); ++i) EXPECT_TRUE(torch::equal(f[i], r[i])) << "parameter " << i;
}

}  // namespace
}  // namespace seer
