// Tests for nn/mlp and nn/runtime.
#include "seer/nn/mlp.h"

#include <gtest/gtest.h>

#include "seer/nn/runtime.h"

namespace seer {
namespace {

TEST(Mlp, ShapesAndParameterCount) {
  Mlp net(MlpOptions{.input = 17, .output = 6, .hidden = 32, .depth = 2});
  const auto y = net->forward(torch::zeros({5, 17}));
  EXPECT_EQ(y.sizes(), (std::vector<int64_t>{5, 6}));
  int64_t n = 0;
  for (const auto& p : net->parameters()) n += p.numel();
  EXPECT_EQ(n, (17 * 32 + 32) + (32 * 32 + 32) + (32 * 6 + 6));
}

TEST(Mlp, TanhOutputIsBounded) {
  torch::manual_seed(0);
  Mlp net(MlpOptions{.input = 3, .output = 1, .hidden = 8, .depth = 1,
                     .output_activation = Activation::kTanh});
  const auto y = net->forward(torch::randn({100, 3}) * 100);
  EXPECT_LE(y.abs().max().item<float>(), 1.0f);
}

TEST(Runtime, ThreadsSettingApplies) {
  SetThreads(2);
  EXPECT_EQ(torch::get_num_threads(), 2);
  SetThreads(1);
  EXPECT_EQ(torch::get_num_threads(), 1);
  const std::string banner = RuntimeBanner();
  EXPECT_NE(banner.find("BLAS:"), std::string::npos);
  EXPECT_NE(banner.find("threads: torch 1"), std::string::npos);
}

TEST(Runtime, UsesOpenBlas) {
  // The setup script installs OpenBLAS; the reference BLAS is 27x slower (performance.md).
  const BlasInfo b = QueryBlas();
  EXPECT_TRUE(b.is_openblas) << b.name << " at " << b.library;
}

}  // namespace
}  // namespace seer
