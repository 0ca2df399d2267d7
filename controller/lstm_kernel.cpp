#include "controller/lstm_kernel.h"

#include <cstdint>
#include <cstdlib>
#include <cstring>

// The vector helpers are internal (anonymous namespace) and inlined into the step functions, so no
// vector value crosses a call boundary whose ABI could differ between the copies.
#pragma GCC diagnostic ignored "-Wpsabi"

// Everything the step functions call is forced inline.
#define L2D_INLINE inline __attribute__((always_inline))

namespace l2d::detail {

namespace {

// The step compiled for the build's baseline instruction set ...
namespace base {
#if defined(__AVX__)
#define L2D_KERNEL_LANES 8
#else
#define L2D_KERNEL_LANES 4
#endif
#include "controller/lstm_kernel_body.inc"
#undef L2D_KERNEL_LANES
}  // namespace base

// ... and for x86-64-v4 (AVX-512), used when the CPU has it. A pragma region rather than a
// compiler flag, so that the rest of the library keeps one instruction set and one Eigen alignment.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define L2D_HAVE_V4_KERNEL 1
#pragma GCC push_options
#pragma GCC target("arch=x86-64-v4")
namespace v4 {
#define L2D_KERNEL_LANES 16
#include "controller/lstm_kernel_body.inc"
#undef L2D_KERNEL_LANES
}  // namespace v4
#pragma GCC pop_options
#endif

bool cpu_has_x86_64_v4() {
#if defined(L2D_HAVE_V4_KERNEL)
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
           __builtin_cpu_supports("avx512cd") && __builtin_cpu_supports("avx512dq") &&
           __builtin_cpu_supports("avx512vl");
#else
    return false;
#endif
}

}  // namespace

void pack_lstm_panels(const float* row_major, int rows, int cols, int block, int col_offset, int total_cols,
                      float* out) {
    for (int r = 0; r < rows; ++r)
        for (int c = 0; c < cols; ++c) {
            const int b = r / block, rr = r % block, cc = c + col_offset;
            out[(static_cast<std::size_t>(b) * total_cols + cc) * block + rr] =
                row_major[static_cast<std::size_t>(r) * cols + c];
        }
}

void select_lstm_kernel(LstmKernelWeights& w) {
    static const bool v4_cpu = cpu_has_x86_64_v4();
    const char* forced = std::getenv("L2D_LSTM_KERNEL");  // "baseline": benchmarks and tests
    const bool force_baseline = forced != nullptr && std::strcmp(forced, "baseline") == 0;
#if defined(L2D_HAVE_V4_KERNEL)
    if (v4_cpu && !force_baseline) {
        w.step = &v4::step_f32;
        w.instruction_set = "x86-64-v4";
        return;
    }
#endif
    w.step = &base::step_f32;
    w.instruction_set = "baseline";
}

}  // namespace l2d::detail
