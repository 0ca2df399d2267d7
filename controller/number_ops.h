// The elementary operations the control laws are written in, for each number type they run on, so
// that each law exists once as a template (architecture: "one law, two number types"): the bridge
// instantiates it with double (this file), training with torch::Tensor, elementwise over a batch
// (tools/train/torch_number_ops.h, which needs libtorch; controller/ does not).
//
// NumberOps<T> is specialised per type T; a law calls NumberOps<T>::f(...) with T deduced from its
// arguments. Each operation means the same for both types (elementwise for tensors), and the double
// ones are the std functions the laws used before they became templates, with their argument order
// (std::max(x, lo), std::clamp), so that the double results are bit-identical to those.
#pragma once

#include <algorithm>
#include <cmath>

namespace l2d {

template <class T>
struct NumberOps;

template <>
struct NumberOps<double> {
    static double sqrt(double x) { return std::sqrt(x); }
    static double pow(double x, double e) { return std::pow(x, e); }
    static double square(double x) { return x * x; }
    static double tanh(double x) { return std::tanh(x); }
    static double clamp_min(double x, double lo) { return std::max(x, lo); }
    static double clamp_max(double x, double hi) { return std::min(x, hi); }
    static double clamp(double x, double lo, double hi) { return std::clamp(x, lo, hi); }
    static double minimum(double a, double b) { return std::min(a, b); }
    static double maximum(double a, double b) { return std::max(a, b); }
    /// max(0, x): +0 for x <= 0 (and for NaN, std::max's first argument), as the Euler engine
    /// always clipped its speeds (controller/kinematics.h).
    static double zero_floor(double x) { return std::max(0.0, x); }
    /// `t >= 0 ? if_nonneg : otherwise` (both already evaluated, as a tensor's where needs).
    static double where_nonneg(double t, double if_nonneg, double otherwise) { return t >= 0.0 ? if_nonneg : otherwise; }
};

}  // namespace l2d
