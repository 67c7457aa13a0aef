// The Preference Transformer and the LSTM reward model (sequence_reward.h).
//
// Written here with torch tensor ops: the multi-head causal self-attention (masks, softmax,
// dropout on the weights), the GPT-2 block (pre-LayerNorm attention and MLP with residuals), the
// token layout and timestep embedding, the preference attention, the masked LSTM recurrence, the
// dropout (drawing from the model's own generator), PT's learning-rate schedule, the training
// loop with early stopping and the windowed relabelling. libtorch provides the layers
// torch::nn::Linear, Embedding, LayerNorm and LSTMCell, the AdamW optimizer and autograd.
// torch::nn::MultiheadAttention and torch::nn::Dropout are not used: the first hides the per-head
// weights the tests check, the second draws from torch's global generator.
#include "seer/pref/sequence_reward.h"

#include <torch/torch.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <limits>
#include <numeric>

#include "seer/core/bytes.h"
#include "seer/core/error.h"
#include "seer/pref/preference_loss.h"

namespace seer {

SequenceNet ParseSequenceNet(const std::string& name) {
  if (name == "pt") return SequenceNet::kTransformer;
  if (name == "lstm") return SequenceNet::kLstm;
  throw Error("unknown sequence reward model '" + name + "' (pt | lstm)");
}

const char* SequenceNetName(SequenceNet n) {
  return n == SequenceNet::kTransformer ? "pt" : "lstm";
}

SequenceBatch::SequenceBatch(int64_t n, int64_t length, int64_t obs_dim, int64_t act_dim)
    : n(n), length(length), obs_dim(obs_dim), act_dim(act_dim) {
  obs.assign(n * length * obs_dim, 0.0f);
  act.assign(n * length * act_dim, 0.0f);
  mask.assign(n * length, 1.0f);
  timestep.assign(n * length, 0);
}

// ---- Pure functions ---------------------------------------------------------------------------

double WarmupCosineLr(int64_t k, int64_t total, double lr, double peak_factor, double warmup) {
  const double peak = lr * peak_factor;
  const int64_t w = std::llround(warmup * static_cast<double>(total));
  if (k >= total) return lr;
  if (k < w) return lr + (peak - lr) * static_cast<double>(k) / static_cast<double>(w);
  const double progress = static_cast<double>(k - w) / static_cast<double>(total - w);
  return lr + (peak - lr) * 0.5 * (1.0 + std::cos(M_PI * progress));
}

torch::Tensor AttentionMask(const torch::Tensor& valid, bool causal) {
  const int64_t T = valid.size(1);
  auto allowed = valid.unsqueeze(2) & valid.unsqueeze(1);  // [B, T, T]: query and key real
  if (causal) {
    allowed = allowed & torch::ones({T, T}, torch::kBool).tril().unsqueeze(0);  // key j ≤ query i
  }
  const auto self = torch::eye(T, torch::kBool).unsqueeze(0);  // a padded query: itself
  return allowed | (self & valid.logical_not().unsqueeze(2));
}

torch::Tensor MaskedSoftmax(const torch::Tensor& scores, const torch::Tensor& allowed) {
  // exp(−inf) = 0: disallowed keys get exactly zero weight; every row has an allowed key.
  return scores.masked_fill(allowed.logical_not(), -std::numeric_limits<float>::infinity())
      .softmax(-1);
}

torch::Tensor StepWeights(const torch::Tensor& alpha, const torch::Tensor& valid) {
  const auto v = valid.to(torch::kFloat32);                  // [B, T]
  const auto n = v.sum(1, /*keepdim=*/true).clamp_min(1.0);  // real queries
  return (alpha * v.unsqueeze(2)).sum(1) / n;                // Σ over real queries i
}

namespace {

constexpr int64_t kEvalBlock = 256;  // sequences per evaluation forward pass

// Dropout whose mask comes from `gen` (inverted: kept units scaled by 1 / (1 − p)).
torch::Tensor Dropout(const torch::Tensor& x, double p, bool training, at::Generator& gen) {
  if (!training || p <= 0) return x;
  const auto keep = torch::empty_like(x).bernoulli_(1.0 - p, gen);
  return x * keep / (1.0 - p);
}

// Flax's lecun_normal for a torch weight [out, in]: a normal truncated to ±2 standard deviations
// (resampled outside), scaled so that the variance is 1 / in (jax's truncated_normal variance
// scaling: stddev √(1/in) / 0.87962566103423978).
void LecunNormal_(torch::Tensor w, at::Generator& gen) {
  auto z = torch::empty_like(w).normal_(0.0, 1.0, gen);
  for (auto bad = z.abs() > 2.0; bad.any().item<bool>(); bad = z.abs() > 2.0) {
    z.masked_scatter_(bad, torch::empty({bad.sum().item<int64_t>()}).normal_(0.0, 1.0, gen));
  }
  const double stddev = std::sqrt(1.0 / static_cast<double>(w.size(1))) / 0.87962566103423978;
  w.copy_(z * stddev);
}

// An orthogonal square matrix from `gen` (Flax's orthogonal(): the Q of a normal matrix's QR,
// signs fixed by R's diagonal), written into the square view w.
void Orthogonal_(torch::Tensor w, at::Generator& gen) {
  const auto a = torch::empty({w.size(0), w.size(1)}).normal_(0.0, 1.0, gen);
  auto [q, r] = torch::linalg_qr(a);
  w.copy_(q * torch::sign(torch::diagonal(r)).unsqueeze(0));
}

struct Forward {
  torch::Tensor step, score, weight;        // [B, L], [B], [B, L]
  torch::Tensor attention, pref_attention;  // PT diagnostics (evaluation only)
};

// ---- PT -----------------------------------------------------------------------------------

// One GPT-2 block: x ← x + drop(W_o · attn(LN₁ x)); x ← x + drop(MLP(LN₂ x)), MLP = E → 4E →
// ReLU → E (PT's code sets the GPT-2 activation to its `activations` flag, relu).
struct BlockImpl : torch::nn::Module {
  BlockImpl(int64_t embd, int heads, double dropout) : heads(heads), dropout(dropout) {
    ln_1 = register_module("ln_1", torch::nn::LayerNorm(torch::nn::LayerNormOptions({embd})));
    c_attn = register_module("c_attn", torch::nn::Linear(embd, 3 * embd));
    c_proj = register_module("c_proj", torch::nn::Linear(embd, embd));
    ln_2 = register_module("ln_2", torch::nn::LayerNorm(torch::nn::LayerNormOptions({embd})));
    c_fc = register_module("c_fc", torch::nn::Linear(embd, 4 * embd));
    mlp_proj = register_module("mlp_proj", torch::nn::Linear(4 * embd, embd));
  }

  // x [B, T, E], allowed [B, T, T]. `weights` (if not null) receives the attention [B, h, T, T].
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& allowed, bool training,
                        at::Generator& gen, torch::Tensor* weights) {
    const int64_t B = x.size(0), T = x.size(1), E = x.size(2), dh = E / heads;
    const auto qkv = c_attn->forward(ln_1->forward(x)).chunk(3, 2);
    const auto q = SplitHeads(qkv[0]), k = SplitHeads(qkv[1]), v = SplitHeads(qkv[2]);
    const auto scores = torch::matmul(q, k.transpose(2, 3)) / std::sqrt(static_cast<double>(dh));
    const auto w = MaskedSoftmax(scores, allowed.unsqueeze(1));
    if (weights) *weights = w;
    const auto a = torch::matmul(Dropout(w, dropout, training, gen), v)
                       .permute({0, 2, 1, 3})
                       .reshape({B, T, E});
    return Residuals(x, a, training, gen);
  }

  // Evaluation only: the block's output at the last token alone [B, 1, E], which attends to every
  // real token (keys_valid [B, T]; the last token is real). Keys and values for all tokens, the
  // query, projection and MLP for the last one: what the relabelling reads, at a fraction of the
  // work.
  torch::Tensor forward_last(const torch::Tensor& x, const torch::Tensor& keys_valid) {
    const int64_t B = x.size(0), T = x.size(1), E = x.size(2), dh = E / heads;
    const auto h = ln_1->forward(x);
    const auto kv =
        torch::linear(h, c_attn->weight.narrow(0, E, 2 * E), c_attn->bias.narrow(0, E, 2 * E))
            .chunk(2, 2);
    const auto x_last = x.narrow(1, T - 1, 1);
    const auto q = torch::linear(h.narrow(1, T - 1, 1), c_attn->weight.narrow(0, 0, E),
                                 c_attn->bias.narrow(0, 0, E));
    const auto scores = torch::matmul(SplitHeads(q), SplitHeads(kv[0]).transpose(2, 3)) /
                        std::sqrt(static_cast<double>(dh));  // [B, h, 1, T]
    const auto w = MaskedSoftmax(scores, keys_valid.view({B, 1, 1, T}));
    const auto a = torch::matmul(w, SplitHeads(kv[1])).permute({0, 2, 1, 3}).reshape({B, 1, E});
    at::Generator none;
    return Residuals(x_last, a, /*training=*/false, none);
  }

  // [B, n, E] → [B, heads, n, E / heads].
  torch::Tensor SplitHeads(const torch::Tensor& t) const {
    const int64_t B = t.size(0), n = t.size(1), dh = t.size(2) / heads;
    return t.reshape({B, n, heads, dh}).permute({0, 2, 1, 3});
  }

  // The attention output `a` projected and added to x, then the MLP's residual.
  torch::Tensor Residuals(const torch::Tensor& x, const torch::Tensor& a, bool training,
                          at::Generator& gen) {
    auto h = x + Dropout(c_proj->forward(a), dropout, training, gen);
    const auto m = mlp_proj->forward(torch::relu(c_fc->forward(ln_2->forward(h))));
    return h + Dropout(m, dropout, training, gen);
  }

  int heads;
  double dropout;
  torch::nn::LayerNorm ln_1{nullptr}, ln_2{nullptr};
  torch::nn::Linear c_attn{nullptr}, c_proj{nullptr}, c_fc{nullptr}, mlp_proj{nullptr};
};
TORCH_MODULE(Block);

struct PtNetImpl : torch::nn::Module {
  PtNetImpl(int64_t obs_dim, int64_t act_dim, const SequenceRewardConfig& c) : c(c) {
    SEER_CHECK(c.embd > 0 && c.heads > 0 && c.embd % c.heads == 0)
        << "pt: embd (" << c.embd << ") must be a positive multiple of heads (" << c.heads << ")";
    SEER_CHECK(c.layers >= 1 && c.n_positions >= 1 && c.pref_attn_embd >= 1)
        << "pt: layers, n_positions and pref_attn_embd must be positive";
    embed_state = register_module("embed_state", torch::nn::Linear(obs_dim, c.embd));
    embed_action = register_module("embed_action", torch::nn::Linear(act_dim, c.embd));
    embed_timestep = register_module("embed_timestep", torch::nn::Embedding(c.n_positions, c.embd));
    embed_ln =
        register_module("embed_ln", torch::nn::LayerNorm(torch::nn::LayerNormOptions({c.embd})));
    for (int l = 0; l < c.layers; ++l) {
      blocks.push_back(
          register_module("block" + std::to_string(l), Block(c.embd, c.heads, c.dropout)));
    }
    ln_f = register_module("ln_f", torch::nn::LayerNorm(torch::nn::LayerNormOptions({c.embd})));
    if (c.weighted_sum) {
      // Query (D), key (D) and the scalar value r̂_t in one projection.
      pref = register_module("pref", torch::nn::Linear(c.embd, 2 * c.pref_attn_embd + 1));
    } else {
      // PT's reward head: Dense(E/2) → ReLU → Dense(1) (activation_final none).
      SEER_CHECK(c.embd >= 2) << "pt: embd must be at least 2 (the head is E → E/2 → 1)";
      head_fc = register_module("head_fc", torch::nn::Linear(c.embd, c.embd / 2));
      head = register_module("head", torch::nn::Linear(c.embd / 2, 1));
    }
  }

  // Flax's defaults, which every module of PT's code keeps (no kernel_init is passed): Dense
  // kernels LeCun normal (LecunNormal_), biases 0; the timestep table nn.Embed's default,
  // N(0, 1/E); LayerNorm 1 / 0 (libtorch's own).
  void Init(at::Generator& gen) {
    torch::NoGradGuard ng;
    for (auto& m : modules(/*include_self=*/false)) {
      if (auto* l = m->as<torch::nn::Linear>()) {
        LecunNormal_(l->weight, gen);
        l->bias.zero_();
      } else if (auto* e = m->as<torch::nn::Embedding>()) {
        e->weight.normal_(0.0, 1.0 / std::sqrt(static_cast<double>(e->weight.size(1))), gen);
      }
    }
  }

  // The 2L tokens (a_1, s_1, a_2, s_2, …) after the embedding LayerNorm and dropout: token 2t is
  // step t's action, 2t + 1 its state, both with step t's timestep embedding.
  torch::Tensor Tokens(const torch::Tensor& obs, const torch::Tensor& act, const torch::Tensor& ts,
                       bool training, at::Generator& gen) {
    const int64_t B = obs.size(0), L = obs.size(1), E = c.embd;
    const auto time = embed_timestep->forward(ts.clamp(0, c.n_positions - 1));
    const auto a_tok = embed_action->forward(act) + time;
    const auto s_tok = embed_state->forward(obs) + time;
    const auto x = torch::stack({a_tok, s_tok}, 2).reshape({B, 2 * L, E});
    return Dropout(embed_ln->forward(x), c.dropout, training, gen);
  }

  static torch::Tensor TokenValid(const torch::Tensor& valid) {
    const int64_t B = valid.size(0), L = valid.size(1);
    return valid.unsqueeze(2).expand({B, L, 2}).reshape({B, 2 * L});
  }

  // The per-step reward of the final outputs of state tokens xs [..., E]: y_t of the head, or the
  // preference attention's value r̂_t.
  torch::Tensor StepReward(const torch::Tensor& xs) {
    if (c.weighted_sum) return pref->forward(xs).narrow(-1, 2 * c.pref_attn_embd, 1).squeeze(-1);
    return head->forward(torch::relu(head_fc->forward(xs))).squeeze(-1);
  }

  Forward forward(const torch::Tensor& obs, const torch::Tensor& act, const torch::Tensor& ts,
                  const torch::Tensor& valid, bool training, at::Generator& gen, bool diag) {
    const int64_t B = obs.size(0), L = obs.size(1), E = c.embd;
    auto x = Tokens(obs, act, ts, training, gen);
    const auto allowed = AttentionMask(TokenValid(valid));
    Forward f;
    for (size_t l = 0; l < blocks.size(); ++l) {
      const bool last = l + 1 == blocks.size();
      x = blocks[l]->forward(x, allowed, training, gen, diag && last ? &f.attention : nullptr);
    }
    x = ln_f->forward(x);
    const auto xs = x.reshape({B, L, 2, E}).select(2, 1);  // the state tokens' outputs
    const auto v = valid.to(torch::kFloat32);
    const auto n = v.sum(1).clamp_min(1.0);
    if (c.weighted_sum) {
      const int64_t D = c.pref_attn_embd;
      const auto p = pref->forward(xs);
      const auto q = p.narrow(2, 0, D), k = p.narrow(2, D, D), r = p.narrow(2, 2 * D, 1);
      // Not causal (PT's code: only padding is masked): every real step sees the whole segment.
      // PT's attention op divides the scores by √(the value's width) = 1: not by √D.
      const auto alpha = MaskedSoftmax(torch::matmul(q, k.transpose(1, 2)),
                                       AttentionMask(valid, /*causal=*/false));
      const auto z = torch::matmul(alpha, r).squeeze(2) * v;  // z_i = Σ_t α_{i,t} r̂_t
      f.step = r.squeeze(2) * v;                              // PT relabels with the value r̂_t
      f.score = z.sum(1) / n;                                 // (1/H) Σ_i z_i over the real steps
      if (diag) {
        f.pref_attention = alpha;
        f.weight = StepWeights(alpha, valid);
      }
    } else {
      f.step = StepReward(xs) * v;
      f.score = f.step.sum(1) / n;  // train_type "mean"
      if (diag) f.weight = v / n.unsqueeze(1);
    }
    return f;
  }

  // Evaluation only: the reward of each sequence's last step [B] (real in every sequence), the
  // last block run at the last state token alone. Equal to forward()'s last step up to rounding:
  // no earlier token's output depends on the last block's other outputs, and the head and the
  // preference attention's value read only that token.
  torch::Tensor last_step(const torch::Tensor& obs, const torch::Tensor& act,
                          const torch::Tensor& ts, const torch::Tensor& valid) {
    at::Generator none;
    auto x = Tokens(obs, act, ts, false, none);
    const auto tok_valid = TokenValid(valid);
    const auto allowed = AttentionMask(tok_valid);
    for (size_t l = 0; l + 1 < blocks.size(); ++l) {
      x = blocks[l]->forward(x, allowed, false, none, nullptr);
    }
    x = blocks.back()->forward_last(x, tok_valid);  // [B, 1, E]: the last state token
    return StepReward(ln_f->forward(x)).squeeze(1);
  }

  SequenceRewardConfig c;
  torch::nn::Linear embed_state{nullptr}, embed_action{nullptr};
  torch::nn::Embedding embed_timestep{nullptr};
  torch::nn::LayerNorm embed_ln{nullptr}, ln_f{nullptr};
  std::vector<Block> blocks;
  torch::nn::Linear pref{nullptr}, head_fc{nullptr}, head{nullptr};
};
TORCH_MODULE(PtNet);

// ---- LSTM ---------------------------------------------------------------------------------

struct LstmNetImpl : torch::nn::Module {
  // PT's LSTMRewardModel at E = embd: encoder [s, a] → E → E/2 → E/2, an LSTM of E/2, head
  // [e_t, h_t] (E) → E/2 → E/4 → E/4 → 1; ReLU and dropout after every hidden layer.
  LstmNetImpl(int64_t obs_dim, int64_t act_dim, const SequenceRewardConfig& c) : c(c) {
    SEER_CHECK(c.embd >= 4 && c.embd % 4 == 0) << "lstm: embd must be a positive multiple of 4";
    const int64_t E = c.embd;
    int64_t in = obs_dim + act_dim;
    for (int64_t w : {E, E / 2, E / 2}) {
      encoder.push_back(
          register_module("enc" + std::to_string(encoder.size()), torch::nn::Linear(in, w)));
      in = w;
    }
    cell = register_module("cell", torch::nn::LSTMCell(E / 2, E / 2));
    in = E;
    for (int64_t w : {E / 2, E / 4, E / 4}) {
      head.push_back(
          register_module("head" + std::to_string(head.size()), torch::nn::Linear(in, w)));
      in = w;
    }
    out = register_module("out", torch::nn::Linear(in, 1));
  }

  // Flax's defaults, as PT's LSTMRewardModel keeps them: Dense kernels LeCun normal, biases 0;
  // the OptimizedLSTMCell's input kernels LeCun normal, its recurrent kernels orthogonal (one
  // H × H matrix per gate), its biases 0 (libtorch's two bias vectors both 0: their sum is
  // Flax's one).
  void Init(at::Generator& gen) {
    torch::NoGradGuard ng;
    for (auto& m : modules(/*include_self=*/false)) {
      if (auto* l = m->as<torch::nn::Linear>()) {
        LecunNormal_(l->weight, gen);
        l->bias.zero_();
      }
    }
    const int64_t H = c.embd / 2;
    LecunNormal_(cell->weight_ih, gen);  // [4H, in]: fan-in `in` for every gate's rows
    for (int g = 0; g < 4; ++g) Orthogonal_(cell->weight_hh.narrow(0, g * H, H), gen);
    cell->bias_ih.zero_();
    cell->bias_hh.zero_();
  }

  torch::Tensor Mlp(std::vector<torch::nn::Linear>& layers, torch::Tensor x, bool training,
                    at::Generator& gen) {
    for (auto& l : layers) x = Dropout(torch::relu(l->forward(x)), c.dropout, training, gen);
    return x;
  }

  Forward forward(const torch::Tensor& obs, const torch::Tensor& act, const torch::Tensor& valid,
                  bool training, at::Generator& gen, bool diag) {
    const int64_t B = obs.size(0), L = obs.size(1), Hd = c.embd / 2;
    const auto e = Mlp(encoder, torch::cat({obs, act}, 2), training, gen);  // [B, L, E/2]
    const auto v = valid.to(torch::kFloat32);
    auto h = torch::zeros({B, Hd}), cs = torch::zeros({B, Hd});
    std::vector<torch::Tensor> hs;
    for (int64_t t = 0; t < L; ++t) {
      auto [h2, c2] = cell->forward(e.select(1, t), std::make_tuple(h, cs));
      // A padded step keeps the state (zero through the leading padding): m·new + (1 − m)·old.
      const auto m = v.select(1, t).unsqueeze(1);
      h = h2 * m + h * (1 - m);
      cs = c2 * m + cs * (1 - m);
      hs.push_back(h);
    }
    const auto H = torch::stack(hs, 1);  // [B, L, E/2]
    Forward f;
    f.step = out->forward(Mlp(head, torch::cat({e, H}, 2), training, gen)).squeeze(2) * v;
    f.score = f.step.sum(1);  // PT's LSTM: train_type "sum"
    if (diag) f.weight = v;
    return f;
  }

  SequenceRewardConfig c;
  std::vector<torch::nn::Linear> encoder, head;
  torch::nn::LSTMCell cell{nullptr};
  torch::nn::Linear out{nullptr};
};
TORCH_MODULE(LstmNet);

}  // namespace

// ---- The model ----------------------------------------------------------------------------

struct SequenceRewardModel::Impl {
  PtNet pt{nullptr};
  LstmNet lstm{nullptr};
  torch::nn::Module* net = nullptr;
  std::unique_ptr<torch::optim::AdamW> opt;
  at::Generator gen;  // dropout

  Forward Run(const torch::Tensor& obs, const torch::Tensor& act, const torch::Tensor& ts,
              const torch::Tensor& valid, bool training, bool diag) {
    if (pt) return pt->forward(obs, act, ts, valid, training, gen, diag);
    return lstm->forward(obs, act, valid, training, gen, diag);
  }

  // Evaluation mode: the reward of each sequence's last step [B].
  torch::Tensor LastStep(const torch::Tensor& obs, const torch::Tensor& act,
                         const torch::Tensor& ts, const torch::Tensor& valid) {
    if (pt) return pt->last_step(obs, act, ts, valid);
    return lstm->forward(obs, act, valid, false, gen, false).step.select(1, obs.size(1) - 1);
  }

  // Rows [begin, end) of a batch as tensors (views of the vectors, no copies).
  struct Rows {
    torch::Tensor obs, act, ts, valid;
  };
  static Rows View(const SequenceBatch& b) {
    Rows r;
    r.obs = torch::from_blob(const_cast<float*>(b.obs.data()), {b.n, b.length, b.obs_dim},
                             torch::kFloat32);
    r.act = torch::from_blob(const_cast<float*>(b.act.data()), {b.n, b.length, b.act_dim},
                             torch::kFloat32);
    r.ts = torch::from_blob(const_cast<int64_t*>(b.timestep.data()), {b.n, b.length}, torch::kLong);
    r.valid = torch::from_blob(const_cast<float*>(b.mask.data()), {b.n, b.length},
                               torch::kFloat32) > 0.5f;
    return r;
  }

  // Evaluation-mode scores [n] of every sequence (blocks of kEvalBlock).
  torch::Tensor Scores(const SequenceBatch& b) {
    torch::InferenceMode guard;
    const Rows r = View(b);
    std::vector<torch::Tensor> parts;
    for (int64_t i = 0; i < b.n; i += kEvalBlock) {
      const int64_t e = std::min(b.n, i + kEvalBlock);
      parts.push_back(Run(r.obs.slice(0, i, e), r.act.slice(0, i, e), r.ts.slice(0, i, e),
                          r.valid.slice(0, i, e), false, false)
                          .score);
    }
    return parts.empty() ? torch::zeros({0}) : torch::cat(parts);
  }
};

SequenceRewardModel::SequenceRewardModel(int64_t obs_dim, int64_t act_dim,
                                         SequenceRewardConfig config, Rng& init_rng)
    : obs_dim_(obs_dim), act_dim_(act_dim), config_(config), impl_(std::make_unique<Impl>()) {
  SEER_CHECK(obs_dim >= 1 && act_dim >= 1) << "sequence reward model: empty observation or action";
  SEER_CHECK(config.seq_len >= 1 && config.batch >= 1 && config.max_epochs >= 1)
      << "sequence reward model: seq_len, batch and max_epochs must be positive";
  SEER_CHECK(config.keep == "best_loss" || config.keep == "last")
      << "sequence reward model: keep '" << config.keep << "' (best_loss, last)";
  auto gen = at::detail::createCPUGenerator(init_rng.Next());
  if (config.net == SequenceNet::kTransformer) {
    impl_->pt = PtNet(obs_dim, act_dim, config);
    impl_->pt->Init(gen);
    impl_->net = impl_->pt.ptr().get();
  } else {
    impl_->lstm = LstmNet(obs_dim, act_dim, config);
    impl_->lstm->Init(gen);
    impl_->net = impl_->lstm.ptr().get();
  }
  impl_->gen = at::detail::createCPUGenerator(init_rng.Next());
  impl_->opt = std::make_unique<torch::optim::AdamW>(
      impl_->net->parameters(),
      torch::optim::AdamWOptions(config.lr).weight_decay(config.weight_decay));
}

SequenceRewardModel::~SequenceRewardModel() = default;

SequenceOutputs SequenceRewardModel::Evaluate(const SequenceBatch& b) const {
  SEER_CHECK(b.obs_dim == obs_dim_ && b.act_dim == act_dim_)
      << "sequence reward model: batch of other observation or action sizes";
  torch::InferenceMode guard;
  const Impl::Rows r = Impl::View(b);
  std::vector<torch::Tensor> step, score, weight, attn, pattn;
  for (int64_t i = 0; i < b.n; i += kEvalBlock) {
    const int64_t e = std::min(b.n, i + kEvalBlock);
    const Forward f = impl_->Run(r.obs.slice(0, i, e), r.act.slice(0, i, e), r.ts.slice(0, i, e),
                                 r.valid.slice(0, i, e), false, true);
    step.push_back(f.step);
    score.push_back(f.score);
    weight.push_back(f.weight);
    if (f.attention.defined()) attn.push_back(f.attention);
    if (f.pref_attention.defined()) pattn.push_back(f.pref_attention);
  }
  SequenceOutputs o;
  o.n = b.n;
  o.length = b.length;
  auto flat = [](const std::vector<torch::Tensor>& parts) {
    if (parts.empty()) return std::vector<float>();
    const auto t = torch::cat(parts).contiguous();
    return std::vector<float>(t.data_ptr<float>(), t.data_ptr<float>() + t.numel());
  };
  o.step = flat(step);
  o.score = flat(score);
  o.weight = flat(weight);
  o.attention = flat(attn);
  o.pref_attention = flat(pattn);
  o.heads = attn.empty() ? 0 : attn[0].size(1);
  return o;
}

double SequenceRewardModel::Accuracy(const SequencePairs& pairs) const {
  if (pairs.size() == 0) return NAN;
  SEER_CHECK(pairs.segments.n == 2 * pairs.size()) << "sequence pairs: two segments per label";
  const auto s = impl_->Scores(pairs.segments);
  int64_t n = 0, correct = 0;
  const float* p = s.data_ptr<float>();
  for (int64_t i = 0; i < pairs.size(); ++i) {
    const Label l = pairs.labels[i];
    if (l != Label::kFirst && l != Label::kSecond) continue;
    correct += (p[2 * i] > p[2 * i + 1]) == (l == Label::kFirst);
    ++n;
  }
  return n > 0 ? static_cast<double>(correct) / n : NAN;
}

namespace {
// The pairs' labels as PreferenceLoss's integers; each must be first, second or equal.
std::vector<int64_t> LossLabels(const SequencePairs& pairs) {
  std::vector<int64_t> labels(pairs.size());
  for (int64_t i = 0; i < pairs.size(); ++i) {
    const Label l = pairs.labels[i];
    SEER_CHECK(l == Label::kFirst || l == Label::kSecond || l == Label::kEqual)
        << "sequence reward model: a pair's label must be first, second or equal";
    labels[i] = static_cast<int64_t>(l);
  }
  return labels;
}
}  // namespace

double SequenceRewardModel::Loss(const SequencePairs& pairs) const {
  if (pairs.size() == 0) return NAN;
  SEER_CHECK(pairs.segments.n == 2 * pairs.size()) << "sequence pairs: two segments per label";
  std::vector<int64_t> labels = LossLabels(pairs);
  const auto s = impl_->Scores(pairs.segments);
  torch::InferenceMode guard;
  return PreferenceLoss(s.view({pairs.size(), 2}),
                        torch::from_blob(labels.data(), {pairs.size()}, torch::kLong), 0.0)
      .item<double>();
}

SequenceTrainStats SequenceRewardModel::Train(const SequencePairs& train,
                                              const SequencePairs& validation, Rng& rng) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  SequenceTrainStats stats;
  const int64_t N = train.size();
  const SequenceBatch& seg = train.segments;
  SEER_CHECK(seg.n == 2 * N && seg.obs_dim == obs_dim_ && seg.act_dim == act_dim_)
      << "sequence reward model: training pairs do not match the model";
  if (N == 0) return stats;
  const Impl::Rows rows = Impl::View(seg);
  std::vector<int64_t> labels_v = LossLabels(train);
  const auto labels_all = torch::from_blob(labels_v.data(), {N}, torch::kLong);
  impl_->gen = at::detail::createCPUGenerator(rng.Next());  // dropout's stream for this training

  const int64_t per_epoch = (N + config_.batch - 1) / config_.batch;
  const int64_t total = per_epoch * config_.max_epochs;
  const bool has_val = validation.size() > 0;
  const bool keep_last = config_.keep == "last";
  double best = std::numeric_limits<double>::infinity();
  std::vector<torch::Tensor> best_params;
  int since_best = 0;
  std::vector<int64_t> perm(N);
  std::vector<int64_t> idx;
  for (int epoch = 0; epoch < config_.max_epochs; ++epoch) {
    impl_->net->train();
    std::iota(perm.begin(), perm.end(), 0);
    for (int64_t i = N - 1; i > 0; --i) std::swap(perm[i], perm[rng.Below(i + 1)]);
    double loss_sum = 0;
    for (int64_t start = 0; start < N; start += config_.batch) {
      const int64_t bs = std::min(config_.batch, N - start);
      idx.resize(2 * bs);
      for (int64_t i = 0; i < bs; ++i) {
        idx[2 * i] = 2 * perm[start + i];
        idx[2 * i + 1] = 2 * perm[start + i] + 1;
      }
      const auto sel = torch::from_blob(idx.data(), {2 * bs}, torch::kLong);
      const auto pair_sel = torch::from_blob(perm.data() + start, {bs}, torch::kLong);
      const Forward f = impl_->Run(rows.obs.index_select(0, sel), rows.act.index_select(0, sel),
                                   rows.ts.index_select(0, sel), rows.valid.index_select(0, sel),
                                   /*training=*/true, /*diag=*/false);
      const auto loss =
          PreferenceLoss(f.score.view({bs, 2}), labels_all.index_select(0, pair_sel), 0.0);
      const double lr =
          WarmupCosineLr(stats.steps, total, config_.lr, config_.peak_factor, config_.warmup);
      for (auto& g : impl_->opt->param_groups()) {
        static_cast<torch::optim::AdamWOptions&>(g.options()).lr(lr);
      }
      impl_->opt->zero_grad();
      loss.backward();
      impl_->opt->step();
      ++stats.steps;
      loss_sum += loss.item<double>() * bs;
    }
    impl_->net->eval();
    stats.epochs = epoch + 1;
    stats.loss = loss_sum / N;
    if (!has_val) continue;
    const double val_loss = Loss(validation);
    stats.validation_losses.push_back(val_loss);
    if (keep_last) continue;                    // every epoch runs; the last parameters stay
    if (val_loss < best - config_.min_delta) {  // PT's EarlyStopping; a NaN never improves
      best = val_loss;
      stats.best_epoch = epoch + 1;
      since_best = 0;
      torch::NoGradGuard ng;
      best_params.clear();
      for (const auto& p : impl_->net->parameters()) best_params.push_back(p.detach().clone());
    } else if (++since_best >= config_.patience) {
      break;
    }
  }
  if (!best_params.empty()) {
    torch::NoGradGuard ng;
    auto params = impl_->net->parameters();
    for (size_t i = 0; i < params.size(); ++i) params[i].copy_(best_params[i]);
  } else {
    stats.best_epoch = stats.epochs;
  }
  impl_->net->eval();
  stats.train_accuracy = Accuracy(train);
  stats.validation_accuracy = has_val ? Accuracy(validation) : NAN;
  stats.validation_loss = has_val ? Loss(validation) : NAN;
  stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  stats.cpu_seconds = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  return stats;
}

SequenceBatch SequenceRewardModel::Window(const float* obs, const float* act, int64_t T,
                                          int64_t t) const {
  SEER_CHECK(t >= 0 && t < T) << "window end " << t << " outside a trajectory of " << T;
  const int64_t W = config_.seq_len;
  SequenceBatch b(1, W, obs_dim_, act_dim_);
  const int64_t first = std::max<int64_t>(0, W - 1 - t);  // the window's first real place
  for (int64_t j = 0; j < W; ++j) {
    const int64_t k = t - (W - 1) + j;  // trajectory step at window place j
    if (j < first) {
      b.mask[j] = 0.0f;  // zero-padded before the trajectory's start, timestep 0
      continue;
    }
    std::copy_n(obs + k * obs_dim_, obs_dim_, b.obs_row(0, j));
    std::copy_n(act + k * act_dim_, act_dim_, b.act_row(0, j));
    b.timestep[j] = j - first + 1;  // PT: 1, 2, … over the window's real steps
  }
  return b;
}

namespace {
// Every window of a trajectory, in blocks of kEvalBlock, through `last` (the rewards of a block's
// windows' last steps).
template <typename Last>
std::vector<float> EachWindow(const SequenceRewardModel& m, const float* obs, const float* act,
                              int64_t T, Last&& last) {
  const int64_t W = m.config().seq_len, od = m.obs_dim(), ad = m.act_dim();
  std::vector<float> out(T);
  for (int64_t t0 = 0; t0 < T; t0 += kEvalBlock) {
    const int64_t n = std::min(kEvalBlock, T - t0);
    SequenceBatch b(n, W, od, ad);
    for (int64_t i = 0; i < n; ++i) {
      const SequenceBatch w = m.Window(obs, act, T, t0 + i);
      std::copy(w.obs.begin(), w.obs.end(), b.obs.begin() + i * W * od);
      std::copy(w.act.begin(), w.act.end(), b.act.begin() + i * W * ad);
      std::copy(w.mask.begin(), w.mask.end(), b.mask.begin() + i * W);
      std::copy(w.timestep.begin(), w.timestep.end(), b.timestep.begin() + i * W);
    }
    const torch::Tensor r = last(b).contiguous();  // label_mode "last"
    std::copy_n(r.data_ptr<float>(), n, out.begin() + t0);
  }
  return out;
}
}  // namespace

std::vector<float> SequenceRewardModel::WindowedRewards(const float* obs, const float* act,
                                                        int64_t T) const {
  return EachWindow(*this, obs, act, T, [&](const SequenceBatch& b) {
    torch::InferenceMode guard;
    const Impl::Rows r = Impl::View(b);
    return impl_->LastStep(r.obs, r.act, r.ts, r.valid);
  });
}

std::vector<float> SequenceRewardModel::FullPassRewards(const float* obs, const float* act,
                                                        int64_t T) const {
  return EachWindow(*this, obs, act, T, [&](const SequenceBatch& b) {
    torch::InferenceMode guard;
    const Impl::Rows r = Impl::View(b);
    return impl_->Run(r.obs, r.act, r.ts, r.valid, false, false).step.select(1, b.length - 1);
  });
}

// The bytes (written here, not torch's archive: libtorch keys an optimizer's saved state by the
// parameters' addresses, so its archive differs between two identical models): a format line,
// the configuration fields that fix the parameters' shapes, then per parameter (in registration
// order) its name, sizes and float values, and its AdamW state (step, first and second moments).
namespace {
constexpr char kFormat[] = "seer sequence reward model 2";  // 2: PT's head and LSTM of PT's code

void PutShape(ByteWriter& w, SequenceNet net, int64_t obs_dim, int64_t act_dim,
              const SequenceRewardConfig& c) {
  w.PutString(kFormat);
  w.Put<int32_t>(static_cast<int32_t>(net));
  for (int64_t v :
       {obs_dim, act_dim, c.embd, static_cast<int64_t>(c.layers), static_cast<int64_t>(c.heads),
        c.n_positions, c.pref_attn_embd, static_cast<int64_t>(c.weighted_sum)}) {
    w.Put<int64_t>(v);
  }
}

void PutTensor(ByteWriter& w, const torch::Tensor& t) {
  const auto c = t.detach().to(torch::kFloat32).contiguous();
  w.PutVector(c.sizes().vec());
  w.PutVector(std::vector<float>(c.data_ptr<float>(), c.data_ptr<float>() + c.numel()));
}

// Reads a tensor of `like`'s sizes (throws seer::Error through the reader otherwise).
torch::Tensor GetTensor(ByteReader& r, const torch::Tensor& like, const std::string& what) {
  const auto sizes = r.GetVector<int64_t>();
  auto values = r.GetVector<float>();
  if (sizes != like.sizes().vec() || static_cast<int64_t>(values.size()) != like.numel()) {
    throw Error(what + ": a saved tensor has other sizes than the model's");
  }
  return torch::from_blob(values.data(), like.sizes(), torch::kFloat32).clone();
}

std::string StateKey(const torch::Tensor& p) {
  return c10::guts::to_string(p.unsafeGetTensorImpl());  // AdamW's own key for a parameter
}
}  // namespace

std::vector<uint8_t> SequenceRewardModel::Save() const {
  ByteWriter w;
  PutShape(w, config_.net, obs_dim_, act_dim_, config_);
  const auto params = impl_->net->named_parameters();
  w.Put<uint64_t>(params.size());
  auto& state = impl_->opt->state();
  for (const auto& item : params) {
    w.PutString(item.key());
    PutTensor(w, item.value());
    const auto it = state.find(StateKey(item.value()));
    w.Put<bool>(it != state.end());
    if (it == state.end()) continue;
    const auto& s = static_cast<const torch::optim::AdamWParamState&>(*it->second);
    w.Put<int64_t>(s.step());
    PutTensor(w, s.exp_avg());
    PutTensor(w, s.exp_avg_sq());
  }
  return w.Take();
}

void SequenceRewardModel::Load(std::span<const uint8_t> data) {
  const std::string what = std::string(SequenceNetName(config_.net)) + " reward model";
  ByteReader r(data, what);
  ByteWriter expected;
  PutShape(expected, config_.net, obs_dim_, act_dim_, config_);
  const auto head = r.GetSpan(expected.bytes().size());
  if (!std::equal(head.begin(), head.end(), expected.bytes().begin())) {
    throw Error(what + ": the saved model is not of this kind, sizes or configuration");
  }
  auto params = impl_->net->named_parameters();
  if (r.Get<uint64_t>() != params.size()) throw Error(what + ": saved parameters differ");
  std::vector<torch::Tensor> values;
  std::vector<std::unique_ptr<torch::optim::AdamWParamState>> states;
  for (const auto& item : params) {
    if (r.GetString() != item.key()) throw Error(what + ": saved parameter names differ");
    values.push_back(GetTensor(r, item.value(), what));
    std::unique_ptr<torch::optim::AdamWParamState> st;
    if (r.Get<bool>()) {
      st = std::make_unique<torch::optim::AdamWParamState>();
      st->step(r.Get<int64_t>());
      st->exp_avg(GetTensor(r, item.value(), what));
      st->exp_avg_sq(GetTensor(r, item.value(), what));
    }
    states.push_back(std::move(st));
  }
  r.ExpectEnd();
  // Everything read and checked: now change the model.
  torch::NoGradGuard ng;
  auto& state = impl_->opt->state();
  for (size_t i = 0; i < params.size(); ++i) {
    const auto& p = params[i].value();
    p.copy_(values[i]);
    state.erase(StateKey(p));
    if (states[i]) state[StateKey(p)] = std::move(states[i]);
  }
  // The learning rate is not saved: the schedule's end value, lr (training is one call).
  for (auto& g : impl_->opt->param_groups()) {
    static_cast<torch::optim::AdamWOptions&>(g.options()).lr(config_.lr);
  }
}

}  // namespace seer
