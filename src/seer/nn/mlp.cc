#include "seer/nn/mlp.h"

#include "seer/core/error.h"
#include "seer/nn/runtime.h"

namespace seer {

torch::Tensor Activate(const torch::Tensor& x, Activation a) {
  switch (a) {
    case Activation::kReLU: return torch::relu(x);
    case Activation::kLeakyReLU: return torch::leaky_relu(x, 0.01);
    case Activation::kTanh: return torch::tanh(x);
    case Activation::kNone: return x;
  }
  return x;
}

MlpImpl::MlpImpl(const MlpOptions& o) : options_(o) {
  SEER_CHECK(o.input > 0 && o.output > 0 && o.hidden > 0 && o.depth >= 0)
      << "MlpOptions: input, output and hidden must be positive";
  int64_t in = o.input;
  for (int i = 0; i <= o.depth; ++i) {
    const int64_t out = i == o.depth ? o.output : o.hidden;
    layers_.push_back(register_module("fc" + std::to_string(i), torch::nn::Linear(in, out)));
    in = out;
  }
}

namespace {

// One layer's product (LinearLayer, 2-D h), on the run's threads when it is large enough
// (ProductThreads).
torch::Tensor LayerProduct(const torch::Tensor& b, const torch::Tensor& h, const torch::Tensor& w,
                           bool vector_output) {
  const ProductThreads threads(h.size(0), w.size(1), w.size(0));
  if (vector_output && w.size(0) == 1) return at::addmv(b, h, w[0]).unsqueeze(1);
  return at::addmm(b, h, w.t());
}

using torch::autograd::AutogradContext;
using torch::autograd::variable_list;

// The activation applied to a layer's fresh pre-activation. ReLU and tanh overwrite it (the same
// kernel as the out-of-place op, so the same values, without a second [rows, out] tensor);
// LeakyReLU keeps it, since its backward reads the input.
torch::Tensor ActivateFresh(torch::Tensor pre, Activation a) {
  switch (a) {
    case Activation::kReLU: return pre.relu_();
    case Activation::kTanh: return pre.tanh_();
    case Activation::kLeakyReLU: return torch::leaky_relu(pre, 0.01);
    case Activation::kNone: return pre;
  }
  return pre;
}

// d(activation)/d(pre-activation) applied to `grad`, with the op autograd's own backward uses:
// ReLU and tanh from the layer's output, LeakyReLU from its input. `owned`: grad is this
// backward's own temporary, so the result may overwrite it (the same kernel, written in place).
torch::Tensor ActivationBackward(torch::Tensor grad, const torch::Tensor& pre,
                                 const torch::Tensor& post, Activation a, bool owned) {
  switch (a) {
    case Activation::kReLU:
      return owned ? at::threshold_backward_out(grad, grad, post, 0)
                   : at::threshold_backward(grad, post, 0);
    case Activation::kLeakyReLU: return at::leaky_relu_backward(grad, pre, 0.01, false);
    case Activation::kTanh:
      return owned ? at::tanh_backward_out(grad, grad, post) : at::tanh_backward(grad, post);
    case Activation::kNone: return grad;
  }
  return grad;
}

// dh = g · W for a layer with one output (g [rows, 1], W [1, in]): every element is the single
// product g_r · W_j, which is what the matrix product computes for an inner size of 1, without
// its packing.
torch::Tensor InputGradient(const torch::Tensor& g, const torch::Tensor& w) {
  if (w.size(0) == 1) return g * w;
  const ProductThreads threads(g.size(0), w.size(0), w.size(1));
  return g.mm(w);
}

// The whole MLP as one autograd node. Inputs: x, then (W_i, b_i) per layer. Forward: for each
// layer h_{i+1} = act(addmm(b_i, h_i, W_iᵀ)), as torch::nn::Linear runs it. Backward, from the
// last layer down, exactly as autograd's AddmmBackward, ExpandBackward and the activation
// backward compute it: g ← act′(g); dW_i = gᵀ·h_i; db_i = Σ_rows g; dh_i = g·W_i.
struct MlpFunction : public torch::autograd::Function<MlpFunction> {
  static torch::Tensor forward(AutogradContext* ctx, torch::Tensor x, at::TensorList params,
                               int64_t activation, int64_t output_activation, bool vector_output) {
    const size_t layers = params.size() / 2;
    std::vector<torch::Tensor> saved = {x};  // h_0, then (pre_i, post_i) per layer
    torch::Tensor h = x;
    for (size_t i = 0; i < layers; ++i) {
      const auto a = static_cast<Activation>(i + 1 < layers ? activation : output_activation);
      const auto pre = LayerProduct(params[2 * i + 1], h, params[2 * i], vector_output);
      h = ActivateFresh(pre, a);
      saved.push_back(a == Activation::kLeakyReLU ? pre : torch::Tensor());
      saved.push_back(h);
    }
    for (const auto& p : params) saved.push_back(p);
    ctx->save_for_backward(saved);
    ctx->saved_data["layers"] = static_cast<int64_t>(layers);
    ctx->saved_data["activation"] = activation;
    ctx->saved_data["output_activation"] = output_activation;
    ctx->saved_data["vector_output"] = vector_output;
    return h;
  }

  static variable_list backward(AutogradContext* ctx, variable_list grad_output) {
    const auto saved = ctx->get_saved_variables();
    const auto layers = static_cast<size_t>(ctx->saved_data["layers"].toInt());
    const auto activation = ctx->saved_data["activation"].toInt();
    const auto output_activation = ctx->saved_data["output_activation"].toInt();
    const bool vector_output = ctx->saved_data["vector_output"].toBool();
    // Gradient slots: x, each parameter, the two activation codes and the vector flag.
    variable_list grads(1 + 2 * layers + 3);
    if (torch::GradMode::is_enabled()) {
      // create_graph: the gradient must itself be differentiable, and the activations saved by
      // forward are not connected to x and the weights. Recompute the layers with autograd.
      std::vector<torch::Tensor> wrt;
      std::vector<size_t> slot;
      torch::Tensor h = saved[0];
      if (ctx->needs_input_grad(0)) wrt.push_back(h), slot.push_back(0);
      for (size_t i = 0; i < layers; ++i) {
        const auto& w = saved[1 + 2 * layers + 2 * i];
        const auto& b = saved[2 + 2 * layers + 2 * i];
        if (ctx->needs_input_grad(1 + 2 * i)) wrt.push_back(w), slot.push_back(1 + 2 * i);
        if (ctx->needs_input_grad(2 + 2 * i)) wrt.push_back(b), slot.push_back(2 + 2 * i);
        const auto a = static_cast<Activation>(i + 1 < layers ? activation : output_activation);
        h = Activate(LayerProduct(b, h, w, vector_output), a);
      }
      const auto g = torch::autograd::grad({h}, wrt, {grad_output[0]}, true, true, true);
      for (size_t k = 0; k < slot.size(); ++k) grads[slot[k]] = g[k];
      return grads;
    }
    torch::Tensor g = grad_output[0];
    bool owned = false;  // g is grad_output until the first product makes a new one
    // Only dx wanted (a frozen network: SAC's critics in the actor step, Q_ξ in SEER's KL): each
    // row's dx depends on that row alone, and a row whose output gradient is exactly zero has
    // dx = 0. min(Q_1, Q_2) sends each row's gradient through one critic, so about half the
    // rows are zero; the rest are gathered and backpropagated alone. Every kept row meets the
    // same element-wise kernels and the same products (each output element of g·W is one dot
    // product over W's rows, whatever the number of rows), so its values are unchanged; the
    // skipped rows get +0 where the dense pass gives ±0.
    torch::Tensor kept;  // the rows backpropagated; undefined: all
    bool weights = false;
    for (size_t k = 1; k <= 2 * layers; ++k) weights = weights || ctx->needs_input_grad(k);
    if (!weights && ctx->needs_input_grad(0) && g.dim() == 2) {
      const auto live = g.ne(0).any(1);
      const int64_t n = live.sum().item<int64_t>();
      if (4 * n <= 3 * g.size(0)) {
        kept = live.nonzero().squeeze(1);
        g = g.index_select(0, kept);
        owned = true;
      }
    }
    for (size_t i = layers; i-- > 0;) {
      const auto a = static_cast<Activation>(i + 1 < layers ? activation : output_activation);
      const auto& pre_all = saved[1 + 2 * i];
      const auto& post_all = saved[2 + 2 * i];
      const auto pre = kept.defined() && pre_all.defined() ? pre_all.index_select(0, kept) : pre_all;
      const auto post = kept.defined() ? post_all.index_select(0, kept) : post_all;
      const auto& input = i == 0 ? saved[0] : saved[2 + 2 * (i - 1)];
      const auto& w = saved[1 + 2 * layers + 2 * i];
      g = ActivationBackward(g, pre, post, a, owned);
      if (ctx->needs_input_grad(1 + 2 * i)) {  // dW: [out, rows] × [rows, in]
        const ProductThreads threads(w.size(0), g.size(0), w.size(1));
        grads[1 + 2 * i] = vector_output && w.size(0) == 1
                               ? at::mv(input.t(), g.squeeze(1)).unsqueeze(0)
                               : g.t().mm(input);
      }
      if (ctx->needs_input_grad(2 + 2 * i)) grads[2 + 2 * i] = g.sum(0);
      if (i > 0 || ctx->needs_input_grad(0)) {  // dh: [rows, out] × [out, in]
        g = InputGradient(g, w);
        owned = true;
      }
    }
    if (ctx->needs_input_grad(0)) {
      grads[0] = kept.defined() ? torch::zeros({saved[0].size(0), g.size(1)}, g.options())
                                      .index_copy_(0, kept, g)
                                : g;
    }
    return grads;
  }
};

}  // namespace

torch::Tensor LinearLayer(const torch::Tensor& x, const torch::Tensor& w, const torch::Tensor& b,
                          bool vector_output) {
  if (x.dim() == 2) return LayerProduct(b, x, w, vector_output);
  const ProductThreads threads(x.numel() / std::max<int64_t>(1, w.size(1)), w.size(1), w.size(0));
  return torch::nn::functional::linear(x, w, b);
}

torch::Tensor MlpImpl::forward_reference(torch::Tensor x) {
  for (size_t i = 0; i < layers_.size(); ++i) {
    const auto& w = layers_[i]->weight;
    const torch::Tensor pre = LinearLayer(x, w, layers_[i]->bias, options_.vector_output);
    const Activation a = i + 1 < layers_.size() ? options_.activation : options_.output_activation;
    // Without gradients nothing else reads the layer's output: activate it in place.
    x = torch::GradMode::is_enabled() ? Activate(pre, a) : ActivateFresh(pre, a);
  }
  return x;
}

torch::Tensor MlpImpl::forward(torch::Tensor x) {
  if (x.dim() != 2 || !torch::GradMode::is_enabled()) return forward_reference(x);
  std::vector<torch::Tensor> params;
  bool any_grad = x.requires_grad();
  for (const auto& l : layers_) {
    params.push_back(l->weight);
    params.push_back(l->bias);
    any_grad = any_grad || l->weight.requires_grad() || l->bias.requires_grad();
  }
  if (!any_grad) return forward_reference(x);
  return MlpFunction::apply(x, at::TensorList(params), static_cast<int64_t>(options_.activation),
                            static_cast<int64_t>(options_.output_activation),
                            options_.vector_output);
}

}  // namespace seer
