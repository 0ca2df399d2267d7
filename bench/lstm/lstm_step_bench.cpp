// One LSTM SVO step (features, normalisation, LSTM, feed-forward, envelope) in Eigen against
// libtorch's forward of one step of the same model (same weights, batch 1, sequence 1, state
// carried), in the same run. Prints both per-step times and the ratio.
// Targets (issue 4): Eigen <= 1.5 us per step and >= 20x faster than libtorch. Also the per-AV
// cost of a tick with 1, 100 and 1,000 AVs, one kernel call per AV against one batched Eigen
// product per layer (issue 12 point 6: batch if faster).
//   lstm_step_bench [model.l2dm]   (default: the shipped model)
#include "controller/lstm_controller.h"

#ifdef L2D_BENCH_WITH_TORCH
#include "tools/train/svo_trainer.h"
#endif

#include <Eigen/Core>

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

/// The AVs' LSTM steps of one tick as one batch: every layer is one matrix-matrix product over the
/// N AVs (Eigen, float), instead of N matrix-vector kernel calls. Benchmark only: it answers
/// whether batching the AVs' steps would be faster (issue 12 point 6), and checks that it gives
/// the kernel's answers.
class BatchedLstm {
public:
    using RowMajor = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    BatchedLstm(const l2d::LstmModelData& d, const l2d::LstmNetwork& net, int n) : net_(net) {
        const auto m = [&](const char* name) {
            const auto& t = d.tensors.at(name);
            return Eigen::MatrixXf(Eigen::Map<const RowMajor>(t.values.data(), t.rows, t.cols));
        };
        w_ih_ = m("lstm.w_ih");
        w_hh_ = m("lstm.w_hh");
        b_ = m("lstm.b_ih") + m("lstm.b_hh");
        w1_ = m("ff1.w");
        b1_ = m("ff1.b");
        w2_ = m("ff2.w");
        b2_ = m("ff2.b");
        w_out_ = m("out.w");
        b_out_ = m("out.b")(0, 0);
        mean_ = Eigen::Map<const Eigen::VectorXf>(d.norm_mean.data(), l2d::kLstmInputs);
        inv_std_ = Eigen::Map<const Eigen::VectorXf>(d.norm_std.data(), l2d::kLstmInputs).cwiseInverse();
        x_.resize(l2d::kLstmInputs, n);
        h_ = Eigen::MatrixXf::Zero(l2d::kLstmHidden, n);
        c_ = Eigen::MatrixXf::Zero(l2d::kLstmHidden, n);
        z_.resize(l2d::kLstmGates, n);
        y1_.resize(l2d::kLstmFf, n);
        y2_.resize(l2d::kLstmFf, n);
        out_.resize(1, n);
    }
    /// One tick: AV k observes obs_at(first + k); writes its acceleration [m/s^2] to accel[k].
    void step(int first, const l2d::LstmPhiTerms& phi, double* accel) {
        const auto n = x_.cols();
        float raw[l2d::kLstmInputs];
        for (Eigen::Index k = 0; k < n; ++k) {
            l2d::lstm_features(obs_at(first + static_cast<int>(k)), phi, net_.feature_idm(), raw);
            x_.col(k) = (Eigen::Map<const Eigen::VectorXf>(raw, l2d::kLstmInputs) - mean_).cwiseProduct(inv_std_);
        }
        z_.noalias() = w_ih_ * x_;
        z_.noalias() += w_hh_ * h_;
        z_.colwise() += b_.col(0);
        // Gates with Eigen's vectorised tanh; sigmoid(u) = (1 + tanh(u/2)) / 2.
        const auto H = l2d::kLstmHidden;
        const auto gate = [&](int g) { return z_.middleRows(g * H, H).array(); };
        const auto sig = [](const auto& u) { return 0.5f * (0.5f * u).tanh() + 0.5f; };
        c_.array() = sig(gate(1)) * c_.array() + sig(gate(0)) * gate(2).tanh();
        h_.array() = sig(gate(3)) * c_.array().tanh();
        y1_.noalias() = w1_ * h_;
        y1_ = (y1_.colwise() + b1_.col(0)).cwiseMax(0.0f);
        y2_.noalias() = w2_ * y1_;
        y2_ = (y2_.colwise() + b2_.col(0)).cwiseMax(0.0f);
        out_.noalias() = w_out_ * y2_;
        for (Eigen::Index k = 0; k < n; ++k) accel[k] = net_.envelope_acceleration_mps2(out_(0, k) + b_out_, phi);
    }

private:
    const l2d::LstmNetwork& net_;
    Eigen::MatrixXf w_ih_, w_hh_, b_, w1_, b1_, w2_, b2_, w_out_;
    float b_out_ = 0;
    Eigen::VectorXf mean_, inv_std_;
    Eigen::MatrixXf x_, h_, c_, z_, y1_, y2_, out_;
};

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
            std::printf("%5d LSTM AVs: %10.2f us per tick, %6.3f us per AV-step (one kernel call per AV)\n", n,
                        tick_us, tick_us / n);
            // The same tick batched; first its answers against the per-AV network's (fresh states).
            BatchedLstm batch(data, *shared, n);
            std::vector<double> a(static_cast<std::size_t>(n));
            double max_diff = 0;
            {
                std::vector<l2d::LstmState> states(static_cast<std::size_t>(n));
                for (int t = 0; t < 20; ++t) {
                    batch.step(t, phi_terms, a.data());
                    for (int k = 0; k < n; ++k)
                        max_diff = std::max(max_diff, std::abs(a[static_cast<std::size_t>(k)] -
                                                               shared->step(obs_at(t + k), phi_terms, states[static_cast<std::size_t>(k)])));
                }
            }
            const double batch_us = time_per_step_us(
                [&](int i) {
                    batch.step(i, phi_terms, a.data());
                    sink = sink + a[0];
                },
                ticks, 5);
            std::printf("%5d LSTM AVs batched: %10.2f us per tick, %6.3f us per AV-step, per-AV / batched %.2fx "
                        "(max |difference| %.1e m/s^2 over 20 ticks)\n",
                        n, batch_us, batch_us / n, tick_us / batch_us, max_diff);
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
