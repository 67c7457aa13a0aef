// MRN, Meta-Reward-Net (Liu et al. 2022, "Meta-Reward-Net: Implicitly Differentiable Reward
// Learning for Preference-based RL"; algorithms.md §b.4, §c.7): the pure pieces of its bi-level
// step, on explicit parameter tensors (libtorch 1.13 has no functional_call).
//
// Inner problem (paper eq. 5): one step of the critic on the TD loss with the learned reward,
//   θ′(ψ) = θ − β ∇_θ L_critic(θ, ψ),  L_critic = E[(Q_1 − y(ψ))²] + E[(Q_2 − y(ψ))²],
//   y(ψ) = r̂_ψ(s, a) + γ · not_done · V̄(s′)   (V̄ from the target critic and the actor, detached).
// Outer problem (paper eq. 6-7): the preference cross-entropy of the virtual critic's Q-values
// at the first (s, a) of each labelled segment, differentiated through θ′(ψ) into ψ.
#pragma once

#include <torch/torch.h>

#include <utility>
#include <vector>

#include "seer/nn/mlp.h"
#include "seer/rl/q_network.h"

namespace seer {

// An Mlp's forward from its parameters params[begin .. begin + 2·layers) in Mlp::parameters()
// order (W_0, b_0, W_1, b_1, ...): `act` after every layer but the last; each layer as the Mlp
// computes it (LinearLayer, with the Mlp's `vector_output`).
torch::Tensor FunctionalMlp(const std::vector<torch::Tensor>& params, size_t begin, size_t layers,
                            torch::Tensor x, Activation act = Activation::kReLU,
                            bool vector_output = false);

// The twin critic (DoubleQCritic: q1's parameters, then q2's, vector outputs) on rows x = [s, a]:
// (Q_1, Q_2), [B].
std::pair<torch::Tensor, torch::Tensor> FunctionalTwinQ(const std::vector<torch::Tensor>& params,
                                                        const torch::Tensor& x);

// θ′ = θ − lr · ∂loss/∂θ with the graph kept (create_graph), so θ′ stays differentiable in
// whatever else `loss` depends on.
std::vector<torch::Tensor> DifferentiableSgdStep(const torch::Tensor& loss,
                                                 const std::vector<torch::Tensor>& params,
                                                 double lr);

// The virtual critic's (Q_1′, Q_2′) at x_outer after one differentiable SGD step from `params`
// on the twin TD loss toward `target` at x_inner (target carries the reward's graph).
std::pair<torch::Tensor, torch::Tensor> MrnVirtualQ(const std::vector<torch::Tensor>& params,
                                                    const torch::Tensor& x_inner,
                                                    const torch::Tensor& target,
                                                    const torch::Tensor& x_outer, double lr);

// ---- Discrete actions (SAC-discrete's twin QNetworks) ------------------------------------------

// The number of parameter tensors of a QNetwork with options `o` (conv W, b for images; fc1 W, b;
// fc2 W, b).
size_t QNetworkParameterCount(const QNetworkOptions& o);
// A QNetwork's forward (q_network.h) from params[begin .. begin + QNetworkParameterCount(o)) in
// its parameters() order: obs [B, obs_size] floats → [B, |A|].
torch::Tensor FunctionalQNetwork(const QNetworkOptions& o, const std::vector<torch::Tensor>& params,
                                 size_t begin, const torch::Tensor& obs);

// The discrete virtual critic: params = Q_1's then Q_2's tensors. One differentiable SGD step on
// (Q_1(s)[a] − y)² + (Q_2(s)[a] − y)² (means over the batch, as SAC-discrete's critic loss) at
// (obs_inner, act_inner [B] int64) toward `target` [B], then (Q_1′(s)[a], Q_2′(s)[a]) at
// (obs_outer, act_outer [P] int64), [P] each.
std::pair<torch::Tensor, torch::Tensor> MrnVirtualQDiscrete(
    const QNetworkOptions& o, const std::vector<torch::Tensor>& params,
    const torch::Tensor& obs_inner, const torch::Tensor& act_inner, const torch::Tensor& target,
    const torch::Tensor& obs_outer, const torch::Tensor& act_outer, double lr);

}  // namespace seer
