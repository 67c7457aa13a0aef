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

// A one-output last layer as matrix-vector products (vector_output) against the matrix product it
// replaces, at the critics' shape (256 wide, batch 256): the same function, other last bits. The
// outputs, the input gradient and every parameter's gradient agree to float rounding.
TEST(Mlp, VectorOutputMatchesTheMatrixProduct) {
  for (const int depth : {0, 2}) {
    const MlpOptions o{.input = 23, .output = 1, .hidden = 256, .depth = depth};
    MlpOptions ov = o;
    ov.vector_output = true;
    torch::manual_seed(11);
    Mlp gemm(o);
    torch::manual_seed(11);
    Mlp gemv(ov);
    const auto x = torch::randn({256, 23}) * 2;
    const auto w = torch::randn({256, 1});
    auto xm = x.clone().requires_grad_(true), xv = x.clone().requires_grad_(true);
    const auto ym = gemm->forward(xm), yv = gemv->forward(xv);
    const auto scale = ym.abs().max().item<double>();
    EXPECT_LT((ym - yv).abs().max().item<double>(), 1e-5 * scale) << "depth " << depth;
    {
      torch::NoGradGuard no_grad;
      EXPECT_LT((gemm->forward(x) - gemv->forward(x)).abs().max().item<double>(), 1e-5 * scale);
    }
    (ym * w).sum().backward();
    (yv * w).sum().backward();
    auto close = [](const torch::Tensor& a, const torch::Tensor& b) {
      return (a - b).abs().max().item<double>() <= 1e-5 * a.abs().max().item<double>();
    };
    EXPECT_TRUE(close(xm.grad(), xv.grad())) << "depth " << depth;
    const auto pm = gemm->parameters(), pv = gemv->parameters();
    ASSERT_EQ(pm.size(), pv.size());
    for (size_t i = 0; i < pm.size(); ++i) {
      EXPECT_TRUE(close(pm[i].grad(), pv[i].grad())) << "depth " << depth << ", parameter " << i;
    }
  }
}

// The fused forward/backward (one autograd node) against the layer-by-layer reference: equal
// outputs and gradients bit for bit, over activations, depths, one output (a critic's) and
// several, frozen weights, inputs that need a gradient, accumulation over two backward passes,
// and a second-order gradient.
TEST(Mlp, FusedBackwardIsBitIdenticalToAutograd) {
  struct Case {
    Activation act, out;
    int depth;
    int64_t output = 3;
    bool vector_output = false;
  };
  int cases = 0;
  for (const Case c : {Case{Activation::kReLU, Activation::kNone, 2},
                       Case{Activation::kReLU, Activation::kNone, 2, 1},
                       Case{Activation::kReLU, Activation::kNone, 0},
                       Case{Activation::kLeakyReLU, Activation::kTanh, 3},
                       Case{Activation::kTanh, Activation::kNone, 1},
                       Case{Activation::kTanh, Activation::kTanh, 2, 1},
                       Case{Activation::kReLU, Activation::kNone, 2, 1, true},
                       Case{Activation::kReLU, Activation::kNone, 0, 1, true}}) {
    for (bool frozen : {false, true}) {
      for (bool x_grad : {false, true}) {
        if (frozen && !x_grad) continue;  // nothing needs a gradient: the plain path runs
        const MlpOptions o{.input = 23, .output = c.output, .hidden = 64, .depth = c.depth,
                           .activation = c.act, .output_activation = c.out,
                           .vector_output = c.vector_output};
        torch::manual_seed(7);
        Mlp fused(o);
        torch::manual_seed(7);
        Mlp ref(o);
        if (frozen) {
          for (auto& p : fused->parameters()) p.requires_grad_(false);
          for (auto& p : ref->parameters()) p.requires_grad_(false);
        }
        auto x = torch::randn({37, 23}) * 2;
        const auto w = torch::randn({37, c.output});
        auto xf = x.clone().requires_grad_(x_grad), xr = x.clone().requires_grad_(x_grad);
        for (int pass = 0; pass < 2; ++pass) {  // the second pass accumulates into .grad
          const auto yf = fused->forward(xf), yr = ref->forward_reference(xr);
          ASSERT_TRUE(torch::equal(yf, yr));
          {  // Without gradients the layers activate in place: the same values.
            torch::NoGradGuard no_grad;
            ASSERT_TRUE(torch::equal(fused->forward(x), yr));
          }
          (yf * w).sum().backward();
          (yr * w).sum().backward();
        }
        if (x_grad) {
          EXPECT_TRUE(torch::equal(xf.grad(), xr.grad()));
        }
        const auto pf = fused->parameters(), pr = ref->parameters();
        for (size_t i = 0; i < pf.size(); ++i) {
          if (frozen) {
            EXPECT_FALSE(pf[i].grad().defined());
          } else {
            EXPECT_TRUE(torch::equal(pf[i].grad(), pr[i].grad())) << "parameter " << i;
          }
        }
        ++cases;
      }
    }
  }
  EXPECT_EQ(cases, 24);
  // Second order (as MRN's meta step needs): d/dx of |∂y/∂x|² through both paths.
  torch::manual_seed(3);
  Mlp fused(MlpOptions{.input = 5, .output = 1, .hidden = 16, .depth = 2,
                       .activation = Activation::kTanh});
  torch::manual_seed(3);
  Mlp ref(MlpOptions{.input = 5, .output = 1, .hidden = 16, .depth = 2,
                     .activation = Activation::kTanh});
  const auto x = torch::randn({4, 5});
  torch::Tensor g2[2];
  for (int k = 0; k < 2; ++k) {
    auto xi = x.clone().requires_grad_(true);
    const auto y = k == 0 ? fused->forward(xi) : ref->forward_reference(xi);
    const auto g = torch::autograd::grad({y.sum()}, {xi}, {}, true, true)[0];
    g2[k] = torch::autograd::grad({g.pow(2).sum()}, {xi})[0];
  }
  EXPECT_TRUE(torch::allclose(g2[0], g2[1], 1e-5, 1e-6));
}

// A frozen network asked only for dx skips the rows whose output gradient is exactly zero (SAC's
// actor step: min(Q_1, Q_2) sends each row through one critic). The skipped rows' dx is exactly
// zero; the kept rows' dx is autograd's dense backward to the last bits, not bit for bit: OpenBLAS
// takes other kernel paths for the gathered rows' products (measured: at most 2.6e-8 on
// gradients of ≈ 0.1), so this change of floating-point results is covered by results/learning-
// unchanged's cheetah runs. At the cpu preset's shapes and at odd ones.
TEST(Mlp, FrozenBackwardSkipsZeroRows) {
  for (const auto [rows, hidden] : {std::pair<int64_t, int64_t>{256, 256}, {37, 64}, {5, 16}}) {
    const MlpOptions o{.input = 23, .output = 1, .hidden = hidden, .depth = 2};
    torch::manual_seed(11);
    Mlp q1_f(o), q2_f(o);
    torch::manual_seed(11);
    Mlp q1_r(o), q2_r(o);
    for (Mlp* m : {&q1_f, &q2_f, &q1_r, &q2_r}) {
      for (auto& p : (*m)->parameters()) p.requires_grad_(false);
    }
    const auto obs = torch::randn({rows, 17});
    const auto act = torch::rand({rows, 6}) * 2 - 1;
    auto af = act.clone().requires_grad_(true), ar = act.clone().requires_grad_(true);
    const auto xf = torch::cat({obs, af}, 1), xr = torch::cat({obs, ar}, 1);
    // Which critic each row's gradient goes through: a seeded half of the rows each, as min()
    // chooses (the fresh critics here would send most rows through one).
    const auto first = torch::rand({rows, 1}) < 0.5;
    const auto qf = torch::where(first, q1_f->forward(xf), q2_f->forward(xf));
    const auto qr = torch::where(first, q1_r->forward_reference(xr), q2_r->forward_reference(xr));
    ASSERT_TRUE(torch::equal(qf, qr));
    // The loss weights each row; every 3rd row gets weight 0, so its gradient reaches neither.
    auto weight = torch::linspace(-1, 2, rows);
    const auto dead = torch::arange(0, rows, 3);
    weight.index_fill_(0, dead, 0);
    (qf.squeeze(1) * weight).sum().backward();
    (qr.squeeze(1) * weight).sum().backward();
    EXPECT_TRUE(torch::allclose(af.grad(), ar.grad(), 1e-5, 1e-7))
        << rows << " rows, width " << hidden << ": max difference "
        << (af.grad() - ar.grad()).abs().max().item<float>();
    // Rows whose gradient reaches neither critic: exactly zero.
    EXPECT_EQ(af.grad().index_select(0, dead).abs().max().item<float>(), 0.0f);
    // Each critic took at most ¾ of the rows, so the skipping path ran for both.
    const int64_t n = first.sum().item<int64_t>();
    EXPECT_LE(4 * n, 3 * rows);
    EXPECT_LE(4 * (rows - n), 3 * rows);
  }
}

TEST(Runtime, ThreadsGoToLargeProductsOnly) {
  SetThreads(2);
  EXPECT_EQ(RunThreads(), 2);
  EXPECT_EQ(torch::get_num_threads(), 1);  // element-wise work and small products: one thread
  EXPECT_TRUE(ProductGainsFromThreads(256, 256, 256));
  EXPECT_FALSE(ProductGainsFromThreads(256, 23, 256));  // a first layer's thin k
  EXPECT_FALSE(ProductGainsFromThreads(256, 256, 1));   // an output layer
  EXPECT_FALSE(ProductGainsFromThreads(1, 256, 256));   // too small
  {
    const ProductThreads thin(1024, 23, 1024);
    EXPECT_EQ(torch::get_num_threads(), 1);
  }
  {
    const ProductThreads large(256, 256, 256);
    EXPECT_EQ(torch::get_num_threads(), 2);
  }
  EXPECT_EQ(torch::get_num_threads(), 1);
  EXPECT_NE(RuntimeBanner().find("threads: 2 for the layers' large matrix products"),
            std::string::npos);
  SetThreads(1);
  {
    const ProductThreads large(256, 256, 256);
    EXPECT_EQ(torch::get_num_threads(), 1);
  }
  const std::string banner = RuntimeBanner();
  EXPECT_NE(banner.find("BLAS:"), std::string::npos);
  EXPECT_NE(banner.find("threads: 1 (torch 1"), std::string::npos);
  EXPECT_NE(banner.find("oneDNN ISA: "), std::string::npos);
}

// The MLP's hidden layers (512 wide, batch 512) on two threads
// give the same values and gradients as on one, to rounding (not bit for bit: OpenBLAS splits
// the work).
TEST(Runtime, LargeProductsOnTwoThreadsAgree) {
  torch::manual_seed(3);
  Mlp net(MlpOptions{.input = 64, .output = 4, .hidden = 512, .depth = 2});
  const auto x = torch::randn({512, 64});
  torch::Tensor y[2], g[2];
  for (int k = 0; k < 2; ++k) {
    SetThreads(k + 1);
    auto xi = x.clone().requires_grad_(true);
    y[k] = net->forward(xi);
    g[k] = torch::autograd::grad({y[k].pow(2).sum()}, {xi})[0];
  }
  SetThreads(1);
  EXPECT_TRUE(torch::allclose(y[0], y[1], 1e-4, 1e-5));
  EXPECT_TRUE(torch::allclose(g[0], g[1], 1e-4, 1e-5));
}

TEST(Runtime, UsesOpenBlas) {
  // The setup script installs OpenBLAS; the reference BLAS is 27x slower (performance.md).
  const BlasInfo b = QueryBlas();
  EXPECT_TRUE(b.is_openblas) << b.name << " at " << b.library;
}

}  // namespace
}  // namespace seer
