#include "seer/nn/init.h"

#include <cmath>
#include <sstream>

#include "seer/core/error.h"
#include "seer/nn/adam_kernel.h"

namespace seer {

void InitFanInUniform(torch::nn::Module& module, Rng& rng) {
  auto gen = at::detail::createCPUGenerator(rng.Next());
  torch::NoGradGuard no_grad;
  for (auto& m : module.modules(/*include_self=*/true)) {
    torch::Tensor w, b;
    if (auto* l = m->as<torch::nn::Linear>()) {
      w = l->weight, b = l->bias;
    } else if (auto* c = m->as<torch::nn::Conv2d>()) {
      w = c->weight, b = c->bias;
    } else {
      continue;
    }
    const double bound = 1.0 / std::sqrt(static_cast<double>(w[0].numel()));
    w.uniform_(-bound, bound, gen);
    if (b.defined()) b.uniform_(-bound, bound, gen);
  }
}

void HardUpdate(torch::nn::Module& to, const torch::nn::Module& from) {
  torch::NoGradGuard no_grad;
  const auto src = from.parameters();
  auto dst = to.parameters();
  SEER_CHECK(src.size() == dst.size()) << "HardUpdate: modules differ";
  for (size_t i = 0; i < src.size(); ++i) dst[i].copy_(src[i]);
}

std::vector<uint8_t> SaveModules(
    const std::vector<std::pair<std::string, torch::nn::Module*>>& m,
    const std::vector<std::pair<std::string, torch::optim::Optimizer*>>& o) {
  torch::serialize::OutputArchive archive;
  for (const auto& [name, module] : m) {
    torch::serialize::OutputArchive sub;
    module->save(sub);
    archive.write(name, sub);
  }
  for (const auto& [name, opt] : o) {
    torch::serialize::OutputArchive sub;
    opt->save(sub);
    archive.write(name, sub);
  }
  std::ostringstream out;
  archive.save_to(out);
  const std::string s = out.str();
  return std::vector<uint8_t>(s.begin(), s.end());
}

void LoadModules(std::span<const uint8_t> data, const std::string& what,
                 const std::vector<std::pair<std::string, torch::nn::Module*>>& m,
                 const std::vector<std::pair<std::string, torch::optim::Optimizer*>>& o) {
  try {
    torch::serialize::InputArchive archive;
    archive.load_from(reinterpret_cast<const char*>(data.data()), data.size());
    for (const auto& [name, module] : m) {
      torch::serialize::InputArchive sub;
      archive.read(name, sub);
      module->load(sub);
    }
    for (const auto& [name, opt] : o) {
      torch::serialize::InputArchive sub;
      archive.read(name, sub);
      opt->load(sub);
    }
  } catch (const c10::Error& e) {
    throw Error(what + ": cannot load saved state: " + e.what_without_backtrace());
  }
}

void InitOrthogonal(torch::nn::Module& module, Rng& rng) {
  auto gen = at::detail::createCPUGenerator(rng.Next());
  torch::NoGradGuard no_grad;
  for (auto& m : module.modules(/*include_self=*/true)) {
    auto* l = m->as<torch::nn::Linear>();
    if (!l) continue;
    const int64_t rows = l->weight.size(0), cols = l->weight.size(1);
    auto a = torch::empty({rows, cols}).normal_(0.0, 1.0, gen);
    if (rows < cols) a = a.t();
    auto [q, r] = torch::linalg_qr(a);  // reduced: q [max, min] with orthonormal columns
    q = q * torch::sign(r.diagonal()).unsqueeze(0);
    if (rows < cols) q = q.t();
    l->weight.copy_(q);
    if (l->bias.defined()) l->bias.zero_();
  }
}

namespace {

void TorchSoftUpdate(torch::Tensor& dst, const torch::Tensor& src, double tau) {
  dst.mul_(1.0 - tau).add_(src, tau);
}

bool SoftFusable(const torch::Tensor& dst, const torch::Tensor& src) {
  auto ok = [](const torch::Tensor& t) {
    return t.scalar_type() == torch::kFloat32 && t.is_contiguous() && t.device().is_cpu();
  };
  return ok(dst) && ok(src) && dst.numel() == src.numel();
}

// The one-pass average against torch's two ops on this CPU, every bit, at sizes that exercise the
// vector loop and its tail.
bool SoftSelfCheck() {
  if (!CpuHasAvx2Fma()) return false;
  torch::NoGradGuard no_grad;
  const auto gen = at::detail::createCPUGenerator(54321);
  for (const double tau : {0.005, 0.01, 0.1}) {
    for (const int64_t n : {1, 7, 13, 64, 1000}) {
      auto a = torch::randn({n}, gen), b = a.clone();
      const auto src = torch::randn({n}, gen);
      for (int k = 0; k < 3; ++k) {
        TorchSoftUpdate(a, src, tau);
        SoftUpdateAvx2(b.data_ptr<float>(), src.data_ptr<float>(), n,
                       static_cast<float>(1.0 - tau), static_cast<float>(tau));
      }
      if (!torch::equal(a, b)) return false;
    }
  }
  return true;
}

}  // namespace

bool FusedSoftUpdateActive() {
  static const bool active = SoftSelfCheck();
  return active;
}

void SoftUpdate(torch::nn::Module& target, const torch::nn::Module& source, double tau) {
  torch::NoGradGuard no_grad;
  const auto src = source.parameters();
  auto dst = target.parameters();
  SEER_CHECK(src.size() == dst.size()) << "SoftUpdate: modules differ";
  // One pass per tensor where it gives torch's bits (FusedSoftUpdateActive), else torch's ops.
  const bool fused = FusedSoftUpdateActive();
  for (size_t i = 0; i < src.size(); ++i) {
    if (fused && SoftFusable(dst[i], src[i])) {
      SoftUpdateAvx2(dst[i].data_ptr<float>(), src[i].data_ptr<float>(), dst[i].numel(),
                     static_cast<float>(1.0 - tau), static_cast<float>(tau));
    } else {
      TorchSoftUpdate(dst[i], src[i], tau);
    }
  }
}

}  // namespace seer
