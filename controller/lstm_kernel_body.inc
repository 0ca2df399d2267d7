// The LSTM step's arithmetic (controller/lstm_kernel.h). Included twice by lstm_kernel.cpp, once
// per instruction set, each time inside its own namespace; not a header of its own.

// One SIMD register of floats: L2D_KERNEL_LANES (set by the includer) is 16 for AVX-512, 8 for AVX,
// 4 for SSE. (A vector wider than the target's registers is legal but GCC 12 compiles parts of it,
// the comparisons and conversions, element by element: 15x slower.)
constexpr int kLanes = L2D_KERNEL_LANES;
typedef float VF __attribute__((vector_size(4 * L2D_KERNEL_LANES)));
typedef std::int32_t VI __attribute__((vector_size(4 * L2D_KERNEL_LANES)));

L2D_INLINE VF load(const float* p) {
    VF v;
    std::memcpy(&v, p, sizeof v);
    return v;
}
L2D_INLINE void store(float* p, const VF& v) { std::memcpy(p, &v, sizeof v); }
L2D_INLINE VF splat(float s) { return VF{} + s; }

/// exp(y) for -18.1 <= y <= 0: y = k ln2 + r with k = round(y / ln2), |r| <= ln2/2 (ln2 split into
/// a short high part and a correction so that k ln2 is exact), exp(r) by its degree-7 Taylor
/// polynomial, 2^k built in the exponent bits.
L2D_INLINE VF exp_nonpositive(const VF& y) {
    const VI k = __builtin_convertvector(y * 1.44269504088896341f - 0.5f, VI);  // y <= 0: rounds
    const VF kf = __builtin_convertvector(k, VF);
    VF r = y - kf * 0.693359375f;
    r = r + kf * 2.12194440e-4f;
    VF p = splat(1.0f / 5040.0f);
    p = p * r + 1.0f / 720.0f;
    p = p * r + 1.0f / 120.0f;
    p = p * r + 1.0f / 24.0f;
    p = p * r + 1.0f / 6.0f;
    p = p * r + 0.5f;
    p = p * r + 1.0f;
    p = p * r + 1.0f;
    const VI bits = (k + 127) << 23;
    VF scale;
    std::memcpy(&scale, &bits, sizeof scale);
    return p * scale;
}

L2D_INLINE VF vtanh(const VF& x) {
    const VF ax = x < 0.0f ? -x : x;
    const VF clipped = ax < 9.0f ? ax : splat(9.0f);
    const VF e = exp_nonpositive(-2.0f * clipped);
    const VF t = (1.0f - e) / (1.0f + e);
    return x < 0.0f ? -t : t;
}

L2D_INLINE VF vsigmoid(const VF& u) { return 0.5f * vtanh(0.5f * u) + 0.5f; }

/// out = bias + W u for W (Rows x Cols) in panels of Block rows.
template <int Rows, int Cols, int Block>
L2D_INLINE void gemv_panels(const float* __restrict w, const float* __restrict bias, const float* __restrict u,
                            float* __restrict out) {
    static_assert(Rows % Block == 0 && Block % kLanes == 0, "rows must split into blocks of SIMD vectors");
    constexpr int kVecs = Block / kLanes;
    for (int b = 0; b < Rows / Block; ++b) {
        VF acc[kVecs];
        for (int k = 0; k < kVecs; ++k) acc[k] = load(bias + b * Block + kLanes * k);
        const float* wb = w + static_cast<std::size_t>(b) * Cols * Block;
        for (int j = 0; j < Cols; ++j) {
            const VF s = splat(u[j]);
            const float* col = wb + static_cast<std::size_t>(j) * Block;
            for (int k = 0; k < kVecs; ++k) acc[k] += load(col + kLanes * k) * s;
        }
        for (int k = 0; k < kVecs; ++k) store(out + b * Block + kLanes * k, acc[k]);
    }
}

float step_f32(const LstmKernelWeights& w, const float* x, float* h, float* c) {
    constexpr int H = kLstmKernelHidden;
    alignas(64) float xh[kLstmKernelGateCols];
    std::memcpy(xh, x, sizeof(float) * kLstmKernelInputs);
    std::memcpy(xh + kLstmKernelInputs, h, sizeof(float) * H);
    alignas(64) float z[kLstmKernelGates];
    gemv_panels<kLstmKernelGates, kLstmKernelGateCols, kLstmKernelBlockRows>(w.w_gates, w.b_gates, xh, z);
    for (int k = 0; k < H; k += kLanes) {
        const VF i = vsigmoid(load(z + k));
        const VF f = vsigmoid(load(z + H + k));
        const VF g = vtanh(load(z + 2 * H + k));
        const VF o = vsigmoid(load(z + 3 * H + k));
        const VF c_new = f * load(c + k) + i * g;
        store(c + k, c_new);
        store(h + k, o * vtanh(c_new));
    }
    alignas(64) float y1[kLstmKernelFf], y2[kLstmKernelFf];
    gemv_panels<kLstmKernelFf, kLstmKernelHidden, kLstmKernelFf>(w.w1, w.b1, h, y1);
    for (int k = 0; k < kLstmKernelFf; k += kLanes) {
        const VF v = load(y1 + k);
        store(y1 + k, v > 0.0f ? v : VF{});
    }
    gemv_panels<kLstmKernelFf, kLstmKernelFf, kLstmKernelFf>(w.w2, w.b2, y1, y2);
    VF acc{};
    for (int k = 0; k < kLstmKernelFf; k += kLanes) {
        const VF v = load(y2 + k);
        acc += (v > 0.0f ? v : VF{}) * load(w.w_out + k);
    }
    float out = w.b_out;
    for (int k = 0; k < kLanes; ++k) out += acc[k];
    return out;
}

