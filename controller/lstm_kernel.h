// The numeric core of one LSTM SVO tick (controller/lstm_model.h): gates GEMV, LSTM cell, two
// ReLU layers and the output unit, on float32 weights in "panel" layout. Internal to
// l2d_controller; LstmNetwork owns the weights and calls lstm_kernel_step once per tick.
//
// Panel layout: a rows x cols matrix is cut into blocks of B rows (B = kLstmKernelBlockRows for the
// gates, all rows for the feed-forward layers); each block is stored column after column, B
// contiguous floats per column. The kernel then streams every weight once, in memory order, while
// a block's accumulators stay in registers.
//
// Instruction sets: the kernel is written with GCC/Clang vector extensions and compiled twice, for
// the build's baseline (8-float vectors with AVX, 4 without) and, in a `#pragma GCC target` region,
// for x86-64-v4 (AVX-512, 16-float vectors); select_lstm_kernel picks the copy the CPU supports when
// a network is loaded. The rest of the build keeps one instruction set and one Eigen alignment.
//
// Nonlinearities: tanh(x) = sign(x) (1 - e) / (1 + e) with e = exp(-2|x|) (|x| clipped at 9, where
// tanh is 1 to float precision), exp by range reduction to [-ln2/2, ln2/2] and a degree-7 Taylor
// polynomial (truncation error < 6e-9 relative); sigmoid(u) = (1 + tanh(u/2)) / 2. Measured against
// libtorch on the shipped golden file: 7e-8 m/s^2 at most, inside the 1e-5 m/s^2 parity bound.
#pragma once

#include <cstddef>

namespace l2d::detail {

inline constexpr int kLstmKernelInputs = 10;
inline constexpr int kLstmKernelHidden = 64;
inline constexpr int kLstmKernelFf = 32;
inline constexpr int kLstmKernelGates = 4 * kLstmKernelHidden;
inline constexpr int kLstmKernelGateCols = kLstmKernelInputs + kLstmKernelHidden;  ///< [x; h]
inline constexpr int kLstmKernelBlockRows = 64;

struct LstmKernelWeights;
using LstmKernelStepFn = float (*)(const LstmKernelWeights&, const float* x, float* h, float* c);

/// Weights of one network, 64-byte aligned. Gates in PyTorch order (i, f, g, o).
struct LstmKernelWeights {
    alignas(64) float w_gates[kLstmKernelGates * kLstmKernelGateCols];  ///< [W_ih | W_hh], panels of 64 rows
    alignas(64) float b_gates[kLstmKernelGates];                         ///< b_ih + b_hh
    alignas(64) float w1[kLstmKernelFf * kLstmKernelHidden];             ///< one panel of 32 rows
    alignas(64) float b1[kLstmKernelFf];
    alignas(64) float w2[kLstmKernelFf * kLstmKernelFf];                 ///< one panel of 32 rows
    alignas(64) float b2[kLstmKernelFf];
    alignas(64) float w_out[kLstmKernelFf];
    float b_out = 0.0f;
    LstmKernelStepFn step = nullptr;   ///< set by select_lstm_kernel
    const char* instruction_set = "";  ///< of the selected copy: "x86-64-v4" or "baseline"
};

/// Copies a row-major rows x cols matrix into panel layout with blocks of `block` rows, at column
/// offset col_offset of a matrix with total_cols columns.
void pack_lstm_panels(const float* row_major, int rows, int cols, int block, int col_offset, int total_cols,
                      float* out);

/// Sets w.step to the copy for this CPU (call once, after filling w). The environment variable
/// L2D_LSTM_KERNEL=baseline forces the baseline copy (to benchmark or test it on an AVX-512 CPU).
void select_lstm_kernel(LstmKernelWeights& w);

/// One tick: x (10 normalised inputs), h and c (64 each, updated in place). Returns the output
/// unit's pre-envelope value z_out. Allocation-free.
inline float lstm_kernel_step(const LstmKernelWeights& w, const float* x, float* h, float* c) {
    return w.step(w, x, h, c);
}

}  // namespace l2d::detail
