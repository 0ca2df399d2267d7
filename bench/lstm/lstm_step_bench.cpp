// One LSTM SVO step (features, normalisation, LSTM, feed-forward, envelope) in Eigen against
// libtorch's forward of one step of the same model (same weights, batch 1, sequence 1, state
// carried), in the same run. Prints both per-step times and the ratio.
// Targets (issue 4): Eigen <= 1.5 us per step and >= 20x faster than libtorch.
//   lstm_step_bench [model.l2dm]   (default: the shipped model)
#include "controller/lstm_controller.h"

#ifdef L2D_BENCH_WITH_TORCH
#include "tools/train/svo_trainer.h"
#endif

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;

/// Median over `repeats` of the mean time per call [us] of `steps` calls.
template <typename F>
double time_per_step_us(F&& step, int steps, int repeats) {
    std::vector<double> t;
    for (int r = 0; r < repeats; ++r) {
        const auto t0 = Clock::now();
        for (int i = 0; i < steps; ++i) step(i);
        t.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count() / steps);
    }
    std::sort(t.begin(), t.end());
    return t[t.size() / 2];
}

/// Observations come from the engine in a run: precomputed here, so that their making is not timed.
const std::vector<l2d::Observation>& observations() {
    static const std::vector<l2d::Observation> obs = [] {
        std::vector<l2d::Observation> v;
        for (int i = 0; i < 4096; ++i)
            v.push_back({20.0 + 10.0 * std::sin(0.01 * i), 12.0 + 2.0 * std::sin(0.013 * i), 12.5});
        return v;
    }();
    return obs;
}
const l2d::Observation& obs_at(int i) { return observations()[static_cast<std::size_t>(i) & 4095]; }

}  // namespace

int main(int argc, char** argv) {
    const std::string path = argc > 1 ? argv[1] : l2d::default_lstm_model_path();
    const l2d::LstmModelData data = l2d::parse_lstm_model(
        [&] {
            std::FILE* f = std::fopen(path.c_str(), "rb");
            if (!f) {
                std::fprintf(stderr, "cannot open %s\n", path.c_str());
                std::exit(2);
            }
            std::string text;
            char buf[65536];
            std::size_t n;
            while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) text.append(buf, n);
            std::fclose(f);
            return text;
        }(),
        path);
    const l2d::LstmNetwork net(data);
    l2d::LstmState state;
    const double phi = 0.785;
    volatile double sink = 0.0;
    const l2d::LstmPhiTerms phi_terms(phi);  // as the controller holds them
    const double eigen_us =
        time_per_step_us([&](int i) { sink = sink + net.step(obs_at(i), phi_terms, state); }, 200000, 7);
    std::printf("eigen   one LSTM step: %8.3f us/step (target <= 1.5; kernel: %s)\n", eigen_us,
                net.kernel_instruction_set());
    // Per-AV control cost in a run with many AVs: one tick = every AV's controller stepped once
    // (each its own state), as the co-simulation loop does, at the model's dt (one network step per tick).
    {
        const auto shared = std::make_shared<const l2d::LstmNetwork>(data);
        for (int n : {1, 100, 1000}) {
            std::vector<l2d::LstmController> avs;
            for (int k = 0; k < n; ++k) avs.emplace_back(shared, phi);
            const int ticks = std::max(20, 200000 / n);
            const double tick_us = time_per_step_us(
                [&](int i) {
                    for (int k = 0; k < n; ++k) sink = sink + avs[static_cast<std::size_t>(k)].acceleration_mps2(obs_at(i + k), 0.1);
                },
                ticks, 5);
            std::printf("%5d LSTM AVs: %10.2f us per tick, %6.3f us per AV-step (one kernel call per AV; not batched)\n", n,
                        tick_us, tick_us / n);
        }
    }
#ifdef L2D_BENCH_WITH_TORCH
    torch::set_num_threads(1);
    torch::InferenceMode guard;
    l2d::train::SvoNet tnet(0.0);
    {
        // Same weights as the Eigen network.
        auto lp = tnet->lstm->named_parameters();
        const auto set = [&](torch::Tensor p, const char* name) {
            const auto& t = data.tensors.at(name);
            p.copy_(torch::tensor(t.values).reshape(p.sizes()));
        };
        set(lp["weight_ih_l0"], "lstm.w_ih");
        set(lp["weight_hh_l0"], "lstm.w_hh");
        set(lp["bias_ih_l0"], "lstm.b_ih");
        set(lp["bias_hh_l0"], "lstm.b_hh");
        set(tnet->ff1->weight, "ff1.w");
        set(tnet->ff1->bias, "ff1.b");
        set(tnet->ff2->weight, "ff2.w");
        set(tnet->ff2->bias, "ff2.b");
        set(tnet->out->weight, "out.w");
        set(tnet->out->bias, "out.b");
    }
    tnet->eval();
    auto h = torch::zeros({1, 1, l2d::kLstmHidden});
    auto c = torch::zeros({1, 1, l2d::kLstmHidden});
    const auto mean = torch::tensor(data.norm_mean);
    const auto stdv = torch::tensor(data.norm_std);
    const auto phi_t = torch::full({1}, static_cast<float>(phi));
    float raw[l2d::kLstmInputs];
    const double torch_us = time_per_step_us(
        [&](int i) {
            l2d::lstm_features(obs_at(i), phi_terms, net.feature_idm(), raw);
            const auto x = ((torch::from_blob(raw, {l2d::kLstmInputs}) - mean) / stdv).reshape({1, 1, l2d::kLstmInputs});
            const auto a = l2d::train::envelope_accel(tnet->forward(x, h, c), phi_t, data.envelope);
            sink = sink + a.item<float>();
        },
        5000, 5);
    std::printf("libtorch one LSTM step: %8.3f us/step\n", torch_us);
    std::printf("ratio libtorch / eigen: %8.1fx (target >= 20)\n", torch_us / eigen_us);
#else
    std::printf("libtorch not found at configure time: libtorch comparison not built\n");
#endif
    return 0;
}
