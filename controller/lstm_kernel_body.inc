// The LSTM step's arithmetic (controller/lstm_kernel.h). Included twice by lstm_kernel.cpp, once
// per instruction set, each time inside its own namespace; not a header of its own.

// 16 floats: one AVX-512 register in the x86-64-v4 copy, two AVX registers (or four SSE ones) in
// the baseline copy; the compiler lowers the operations to whatever the target has.
typedef float V16 __attribute__((vector_size(64)));
typedef std::int32_t I16 __attribute__((vector_size(64)));
constexpr int kLanes = 16;

L2D_INLINE V16 load(const float* p) {
    V16 v;
    std::memcpy(&v, p, sizeof v);
    return v;
}
L2D_INLINE void store(float* p, const V16& v) { std::memcpy(p, &v, sizeof v); }
L2D_INLINE V16 splat(float s) { return V16{} + s; }

/// exp(y) for -18.1 <= y <= 0: y = k ln2 + r with k = round(y / ln2), |r| <= ln2/2 (ln2 split into
/// a short high part and a correction so that k ln2 is exact), exp(r) by its degree-7 Taylor
/// polynomial, 2^k built in the exponent bits.
L2D_INLINE V16 exp_nonpositive(const V16& y) {
    const I16 k = __builtin_convertvector(y * 1.44269504088896341f - 0.5f, I16);  // y <= 0: rounds
    const V16 kf = __builtin_convertvector(k, V16);
    V16 r = y - kf * 0.693359375f;
    r = r + kf * 2.12194440e-4f;
    V16 p = splat(1.0f / 5040.0f);
    p = p * r + 1.0f / 720.0f;
    p = p * r + 1.0f / 120.0f;
    p = p * r + 1.0f / 24.0f;
    p = p * r + 1.0f / 6.0f;
    p = p * r + 0.5f;
    p = p * r + 1.0f;
    p = p * r + 1.0f;
    const I16 bits = (k + 127) << 23;
    V16 scale;
    std::memcpy(&scale, &bits, sizeof scale);
    return p * scale;
}

L2D_INLINE V16 tanh16(const V16& x) {
    const V16 ax = x < 0.0f ? -x : x;
    const V16 clipped = ax < 9.0f ? ax : splat(9.0f);
    const V16 e = exp_nonpositive(-2.0f * clipped);
    const V16 t = (1.0f - e) / (1.0f + e);
    return x < 0.0f ? -t : t;
}

L2D_INLINE V16 sigmoid16(const V16& u) { return 0.5f * tanh16(0.5f * u) + 0.5f; }

/// out = bias + W u for W (Rows x Cols) in panels of Block rows.
template <int Rows, int Cols, int Block, typename T>
L2D_INLINE void gemv_panels(const T* __restrict w, const float* __restrict bias, const float* __restrict u,
                        float* __restrict out) {
    static_assert(Rows % Block == 0 && Block % kLanes == 0, "rows must split into blocks of 16-float vectors");
    constexpr int kVecs = Block / kLanes;
    for (int b = 0; b < Rows / Block; ++b) {
        V16 acc[kVecs];
        for (int k = 0; k < kVecs; ++k) acc[k] = load(bias + b * Block + kLanes * k);
        const T* wb = w + static_cast<std::size_t>(b) * Cols * Block;
        for (int j = 0; j < Cols; ++j) {
            const V16 s = splat(u[j]);
            const T* col = wb + static_cast<std::size_t>(j) * Block;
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
        const V16 i = sigmoid16(load(z + k));
        const V16 f = sigmoid16(load(z + H + k));
        const V16 g = tanh16(load(z + 2 * H + k));
        const V16 o = sigmoid16(load(z + 3 * H + k));
        const V16 c_new = f * load(c + k) + i * g;
        store(c + k, c_new);
        store(h + k, o * tanh16(c_new));
    }
    alignas(64) float y1[kLstmKernelFf], y2[kLstmKernelFf];
    gemv_panels<kLstmKernelFf, kLstmKernelHidden, kLstmKernelFf>(w.w1, w.b1, h, y1);
    for (int k = 0; k < kLstmKernelFf; k += kLanes) {
        const V16 v = load(y1 + k);
        store(y1 + k, v > 0.0f ? v : V16{});
    }
    gemv_panels<kLstmKernelFf, kLstmKernelFf, kLstmKernelFf>(w.w2, w.b2, y1, y2);
    V16 acc{};
    for (int k = 0; k < kLstmKernelFf; k += kLanes) {
        const V16 v = load(y2 + k);
        acc += (v > 0.0f ? v : V16{}) * load(w.w_out + k);
    }
    float out = w.b_out;
    for (int k = 0; k < kLanes; ++k) out += acc[k];
    return out;
}

