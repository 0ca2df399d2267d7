// NumberOps<torch::Tensor> (controller/number_ops.h): the operations of the templated control laws
// (IDM, safety filter, LSTM features and envelope in controller/) on float32 tensors, elementwise,
// each the libtorch operation the training's laws used before they became templates (so that a
// training run's arithmetic, and the model it writes, stayed bit-identical). Everything stays in
// the autograd graph.
#pragma once

#include "controller/number_ops.h"

#include <torch/torch.h>

namespace l2d {

template <>
struct NumberOps<torch::Tensor> {
    using T = torch::Tensor;
    static T sqrt(const T& x) { return torch::sqrt(x); }
    static T pow(const T& x, const T& e) { return torch::pow(x, e); }
    static T pow(const T& x, double e) { return torch::pow(x, e); }
    static T square(const T& x) { return x.pow(2); }
    static T tanh(const T& x) { return torch::tanh(x); }
    static T clamp_min(const T& x, double lo) { return x.clamp_min(lo); }
    static T clamp_max(const T& x, double hi) { return x.clamp_max(hi); }
    static T clamp(const T& x, double lo, double hi) { return x.clamp(lo, hi); }
    static T minimum(const T& a, const T& b) { return torch::minimum(a, b); }
    static T maximum(const T& a, const T& b) { return torch::maximum(a, b); }
    /// max(a, b) with a constant a, broadcast to b's shape.
    static T maximum(double a, const T& b) { return torch::maximum(torch::full_like(b, a), b); }
    /// max(0, x), through clamp_min (its gradient passes at x = 0, as the rollouts always had it).
    static T zero_floor(const T& x) { return x.clamp_min(0.0); }
    static T where_nonneg(const T& t, const T& if_nonneg, const T& otherwise) {
        return torch::where(t >= 0, if_nonneg, otherwise);
    }
};

}  // namespace l2d
