// The LSTM social-value-orientation (SVO) network of the seed paper, its inference (no libtorch:
// Eigen vectors for state and inputs, the arithmetic in controller/lstm_kernel.h) and its model file
// format (.l2dm). Training lives in tools/train (libtorch).
//
// Network, per tick of the model (its dt_s: 0.1 s for the shipped model, lstm_controller.h):
//   x  = (features(s, dv, v, phi) - mean) / std                      10 inputs, float
//   LSTM, one layer, 64 units, PyTorch gate order (i, f, g, o):
//     z = W_ih x + b_ih + W_hh h + b_hh ;  i, f, o = sigmoid(.) ; g = tanh(.)
//     c <- f * c + i * g ;  h <- o * tanh(c)
//   y1 = relu(W1 h + b1) (32) ;  y2 = relu(W2 y1 + b2) (32) ;  z_out = w_out . y2 + b_out
//   t  = tanh(z_out);  a = a_hi(phi) t if t >= 0, else -a_lo t   (the phi-dependent envelope below)
// (h, c) is carried from tick to tick and starts at zero; one step is constant work and
// allocation-free (fixed-size arrays). Dropout exists only in training.
//
// Features (raw, before normalisation; s = gap [m], v = own speed, v_l = leader speed [m/s],
// dv = v_l - v). None depends on dt; dt enters only through the recurrence, which was trained on
// data resampled to dt_s, so the model must be stepped at (about) that dt.
//   0 gap_m              s
//   1 dv_mps             v_l - v
//   2 speed_mps          v
//   3 phi_rad            phi
//   4 cos_phi            cos(phi)
//   5 sin_phi            sin(phi)
//   6 headway_s          min(max(s, 0) / max(v, 0.5), 10)      time headway, clipped
//   7 inv_gap_1pm        1 / max(s, 1)
//   8 closing_rate_1ps   dv / max(s, 1)                          inverse time-to-collision
//   9 idm_gap_accel_mps2 the IDM's interaction part a_max [1 - (s*/s)^2] of a reference human at
//                        (s, v, v_l), clipped to [-9, a_max] m/s^2 (idm_interaction_acceleration_mps2
//                        of controller/idm.h, parameters a_max, b, s0, tau from the model file's
//                        feature_idm line). A car-following prior with no desired speed, so it holds
//                        at any speed: the network need only learn how the human and the social
//                        objective deviate from it. (Version 2 had the full IDM here, with the
//                        OpenACC human's v0 = 17.3 m/s: above that speed the prior signalled braking
//                        whatever the gap, and the AV could not follow a freeway lead. Version 1
//                        had the leader speed v_l, a linear combination of dv and v.)
//
// Envelope (phi in [0, pi/2]): a_lo = a_min_mps2 (constant: braking authority never depends on
// selfishness), a_hi(phi) = a_max0_mps2 + a_max_gain_mps2 * sin(phi). Default (comfort_envelope):
// -3.0 and 1.5 + 0.5 sin(phi) m/s^2: ACC comfort limits (ISO 15622 lets an ACC brake at up to
// 3.5 m/s^2 and accelerate at up to 2 m/s^2), enough for the network itself to follow the braking
// of real freeway leads (I-24 drives reach -3 m/s^2) without leaving it to the safety filter.
// The seed paper's [-0.6, 0.5 + 0.5 sin(phi)] (up to [-0.6, 1.0]) is paper_envelope(), kept for the
// reproduction; with it the AV cannot brake like its leader and relies on the filter.
// The mapping keeps z_out = 0 at a = 0 for every phi and scales positive outputs by a_hi(phi): for
// a given network output, |a| (and so U_self) never falls as phi rises. (Version 1 mapped tanh onto
// the interval's centre and radius, which moved z_out = 0 with phi and weakened braking as phi rose.)
// The loader insists the envelope lies inside [-4.5, 2.5] m/s^2 (kLstmAccelFloorMps2,
// kLstmAccelCeilMps2: SUMO's default passenger car limits) for every phi in [0, pi/2].
//
// File format, version 3 (text, UTF-8/ASCII, '\n' line ends):
//   L2DM 3                                   magic and format version (first line)
//   # ...                                    comments (anywhere before the checksum)
//   arch lstm inputs 10 hidden 64 ff 32 32 outputs 1
//   features <10 names, in the order above>
//   dt_s <step the model was trained at [s]>
//   envelope <a_min_mps2> <a_max0_mps2> <a_max_gain_mps2>
//   feature_idm <a_max_mps2> <b_mps2> <s0_m> <tau_s>   reference IDM of feature 9 (no v0, delta)
//   norm_mean <10 numbers>
//   norm_std <10 numbers, > 0>
//   meta <key> <value...>                    training metadata, free text value (any number)
//   tensor <name> <rows> <cols>              followed by rows lines of cols numbers, for
//     lstm.w_ih 256x10, lstm.w_hh 256x64, lstm.b_ih 256x1, lstm.b_hh 256x1,
//     ff1.w 32x64, ff1.b 32x1, ff2.w 32x32, ff2.b 32x1, out.w 1x32, out.b 1x1
//   checksum fnv1a64 <16 lowercase hex digits>   FNV-1a 64 over every byte before this line
// Numbers are written with 9 significant digits, which round-trips float32 exactly.
#pragma once

#include "../common/checksum.h"
#include "car_following.h"
#include "idm.h"
#include "lstm_kernel.h"
#include "number_ops.h"

#include <Eigen/Core>

// The libraries were compiled with Eigen's alignment fixed at 32 bytes (top-level CMakeLists.txt,
// L2D_EIGEN_ALIGNMENT), and LstmState and LstmNetwork hold fixed-size Eigen members: a program
// compiled with another alignment (16 bytes, Eigen's default without AVX) would lay them out
// differently from the libraries that read them. CMake's Learn2Drive::controller and pkg-config's
// learn2drive-controller add the definitions; a build that has neither stops here.
#if EIGEN_MAX_ALIGN_BYTES != 32 || EIGEN_MAX_STATIC_ALIGN_BYTES != 32
#error "Learn2Drive: compile with -DEIGEN_MAX_ALIGN_BYTES=32 -DEIGEN_MAX_STATIC_ALIGN_BYTES=32, as its libraries were (CMake: link Learn2Drive::controller; pkg-config: --cflags learn2drive-controller)"
#endif

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace l2d {

inline constexpr int kLstmFormatVersion = 3;
inline constexpr int kLstmInputs = 10;
inline constexpr int kLstmHidden = 64;
inline constexpr int kLstmGates = 4 * kLstmHidden;
inline constexpr int kLstmFf = 32;
/// Hard outer bounds of any envelope [m/s^2].
inline constexpr double kLstmAccelFloorMps2 = -4.5;
inline constexpr double kLstmAccelCeilMps2 = 2.5;

/// Feature names, in input order (written to and checked against the model file).
extern const char* const kLstmFeatureNames[kLstmInputs];

/// Lower clip of the IDM feature [m/s^2].
inline constexpr double kLstmIdmFeatureFloorMps2 = -9.0;

/// What depends on phi alone, computed once per angle (a controller's phi is fixed).
struct LstmPhiTerms {
    double phi_rad = 0.0;
    double cos_phi = 1.0;
    double sin_phi = 0.0;
    explicit LstmPhiTerms(double phi_rad = 0.0);  ///< the SVO angle [rad], not checked
};

/// The features that come from sensing (0-2 and 6-9 of the list above; 3-5 are phi's), written
/// once for every number type T (controller/number_ops.h): double in lstm_features, torch::Tensor
/// (elementwise over a batch) in training (tools/train/svo_tensors.h lstm_features_t).
template <class T>
struct LstmSensingFeatures {
    T gap_m, dv_mps, speed_mps;                                // 0-2
    T headway_s, inv_gap_1pm, closing_rate_1ps, idm_gap_accel_mps2;  // 6-9
};

template <class T>
LstmSensingFeatures<T> lstm_sensing_features(const T& gap_m, const T& speed_mps, const T& leader_speed_mps,
                                             const IdmParams& feature_idm) {
    using Ops = NumberOps<T>;
    const T dv = leader_speed_mps - speed_mps;
    const T s_floor = Ops::clamp_min(gap_m, 1.0);
    const T a_idm =
        idm_interaction_acceleration_mps2(feature_idm, gap_m, Ops::clamp_min(speed_mps, 0.0), leader_speed_mps);
    return {gap_m,
            dv,
            speed_mps,
            Ops::clamp_max(Ops::clamp_min(gap_m, 0.0) / Ops::clamp_min(speed_mps, 0.5), 10.0),
            1.0 / s_floor,
            dv / s_floor,
            Ops::clamp(a_idm, kLstmIdmFeatureFloorMps2, feature_idm.a_max_mps2)};
}

/// Raw (unnormalised) features of one observation at angle phi, list above; feature_idm is the
/// reference IDM of feature 9.
void lstm_features(const Observation& obs, const LstmPhiTerms& phi, const IdmParams& feature_idm,
                   float out[kLstmInputs]);
inline void lstm_features(const Observation& obs, double phi_rad, const IdmParams& feature_idm,
                          float out[kLstmInputs]) {
    lstm_features(obs, LstmPhiTerms(phi_rad), feature_idm, out);
}

/// Defaults: the comfort envelope [-3.0, 1.5 + 0.5 sin(phi)] m/s^2 (header comment).
struct LstmEnvelope {
    double a_min_mps2 = -3.0;
    double a_max0_mps2 = 1.5;
    double a_max_gain_mps2 = 0.5;
    double lower_mps2(double /*phi_rad*/) const { return a_min_mps2; }
    double upper_mps2(double phi_rad) const;
    /// upper_mps2 from sin(phi) already at hand.
    double upper_from_sin_mps2(double sin_phi) const { return a_max0_mps2 + a_max_gain_mps2 * sin_phi; }
};

/// The envelope's map of the network output z_out to an acceleration [m/s^2] (header comment),
/// written once for every number type T (controller/number_ops.h): t = tanh(z_out), a = a_hi t for
/// t >= 0, else -a_min t, with a_hi_mps2 = upper_mps2(phi) of the row. double in
/// LstmNetwork::envelope_acceleration_mps2, torch::Tensor in training (envelope_accel_upper).
template <class T>
T lstm_envelope_acceleration_mps2(const T& z_out, const T& a_hi_mps2, double a_min_mps2) {
    const T t = NumberOps<T>::tanh(z_out);
    return NumberOps<T>::where_nonneg(t, a_hi_mps2 * t, -a_min_mps2 * t);
}

/// The default envelope (comfort limits) and the seed paper's [-0.6, 0.5 + 0.5 sin(phi)] m/s^2.
inline LstmEnvelope comfort_envelope() { return {}; }
inline LstmEnvelope paper_envelope() { return {-0.6, 0.5, 0.5}; }


/// Everything a model file holds, with plain row-major vectors (what the training tool fills in
/// and what the parser produces before it checks dimensions).
struct LstmModelData {
    int inputs = kLstmInputs;
    int hidden = kLstmHidden;
    int ff1 = kLstmFf;
    int ff2 = kLstmFf;
    int outputs = 1;
    std::vector<std::string> feature_names;
    double dt_s = 1.0 / 30.0;
    LstmEnvelope envelope;
    IdmParams feature_idm;  ///< reference IDM of feature 9 (v0_mps and delta unused, not stored)
    std::vector<float> norm_mean, norm_std;
    std::vector<std::pair<std::string, std::string>> meta;
    struct Tensor {
        int rows = 0;
        int cols = 0;
        std::vector<float> values;  ///< row-major
    };
    std::map<std::string, Tensor> tensors;  ///< names as in the format above
};

/// The model file text (checksum appended). Writes whatever dimensions `data` has, so that
/// tests can produce files the loader must reject.
std::string format_lstm_model(const LstmModelData& data);

/// Parses a model file's text; `source` names it in error messages. Throws ControllerError
/// "lstm model '<source>': <problem>" for an unknown magic or version, a missing checksum line
/// (truncated file), a checksum mismatch (corrupt file), malformed lines or numbers, dimensions
/// other than this build's (10 inputs, 64 hidden, 32+32 feed-forward, 1 output), a feature list
/// other than kLstmFeatureNames, non-positive dt or std, an envelope outside [-4.5, 2.5], or a
/// missing or invalid feature_idm line.
LstmModelData parse_lstm_model(std::string_view text, const std::string& source);

/// Recurrent state carried between ticks.
struct LstmState {
    Eigen::Matrix<float, kLstmHidden, 1> h = Eigen::Matrix<float, kLstmHidden, 1>::Zero();
    Eigen::Matrix<float, kLstmHidden, 1> c = Eigen::Matrix<float, kLstmHidden, 1>::Zero();
    void reset() {
        h.setZero();
        c.setZero();
    }
};

/// The loaded network with fixed-size weights. Large (~90 kB): hold it by pointer.
/// Thread-safe for concurrent step() calls with distinct states (the weights are read-only).
class LstmNetwork {
public:
    explicit LstmNetwork(const LstmModelData& data);  ///< data must have passed parse checks
    /// Reads and parses `path` (errors as parse_lstm_model, plus "cannot open" and, through
    /// common/input_file.h, a path that is not a regular file or is above kMaxModelFileBytes).
    static LstmNetwork load(const std::string& path);
    /// The same network as load(path), shared: the file is read and checked every call, and parsed
    /// only when its path or bytes differ from the previous call's (a run makes one controller per
    /// AV as it departs; parsing the text costs milliseconds, reading it microseconds).
    static std::shared_ptr<const LstmNetwork> load_shared(const std::string& path);

    /// One tick: advances `state` and returns the acceleration [m/s^2] inside the envelope. The
    /// kernel of the per-tick path: it checks nothing (a NaN observation gives a finite but
    /// meaningless command; phi outside [0, pi/2] extrapolates). LstmController (lstm_controller.h)
    /// and the Python module check the observation, dt and phi before calling it.
    double step(const Observation& obs, const LstmPhiTerms& phi, LstmState& state) const;
    double step(const Observation& obs, double phi_rad, LstmState& state) const {
        return step(obs, LstmPhiTerms(phi_rad), state);
    }
    /// Same, from already-normalised inputs; returns the pre-envelope output z_out.
    float step_normalised(const Eigen::Matrix<float, kLstmInputs, 1>& x, LstmState& state) const;

    double dt_s() const { return dt_s_; }
    const LstmEnvelope& envelope() const { return envelope_; }
    const IdmParams& feature_idm() const { return feature_idm_; }
    /// Instruction set of the step kernel in use: "x86-64-v4" (AVX-512) or "baseline".
    const char* kernel_instruction_set() const { return weights_.instruction_set; }
    double envelope_acceleration_mps2(float z_out, const LstmPhiTerms& phi) const;
    double envelope_acceleration_mps2(float z_out, double phi_rad) const {
        return envelope_acceleration_mps2(z_out, LstmPhiTerms(phi_rad));
    }

private:
    detail::LstmKernelWeights weights_;  ///< all weights, packed for the kernel (controller/lstm_kernel.h)
    Eigen::Matrix<float, kLstmInputs, 1> mean_;
    Eigen::Matrix<float, kLstmInputs, 1> inv_std_;
    double dt_s_ = 0.0;
    LstmEnvelope envelope_;
    IdmParams feature_idm_;
};

}  // namespace l2d
