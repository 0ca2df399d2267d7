#include "controller/lstm_model.h"

#include "common/input_file.h"
#include "controller/registry.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <mutex>
#include <sstream>

namespace l2d {

const char* const kLstmFeatureNames[kLstmInputs] = {
    "gap_m",   "dv_mps",    "speed_mps",   "phi_rad",          "cos_phi",
    "sin_phi", "headway_s", "inv_gap_1pm", "closing_rate_1ps", "idm_gap_accel_mps2"};

LstmPhiTerms::LstmPhiTerms(double phi) : phi_rad(phi), cos_phi(std::cos(phi)), sin_phi(std::sin(phi)) {}

void lstm_features(const Observation& obs, const LstmPhiTerms& phi, const IdmParams& feature_idm,
                   float out[kLstmInputs]) {
    const LstmSensingFeatures<double> f =
        lstm_sensing_features(obs.gap_m, obs.speed_mps, obs.leader_speed_mps, feature_idm);
    out[0] = static_cast<float>(f.gap_m);
    out[1] = static_cast<float>(f.dv_mps);
    out[2] = static_cast<float>(f.speed_mps);
    out[3] = static_cast<float>(phi.phi_rad);
    out[4] = static_cast<float>(phi.cos_phi);
    out[5] = static_cast<float>(phi.sin_phi);
    out[6] = static_cast<float>(f.headway_s);
    out[7] = static_cast<float>(f.inv_gap_1pm);
    out[8] = static_cast<float>(f.closing_rate_1ps);
    out[9] = static_cast<float>(f.idm_gap_accel_mps2);
}

double LstmEnvelope::upper_mps2(double phi_rad) const { return upper_from_sin_mps2(std::sin(phi_rad)); }

namespace {

const char* const kTensorOrder[] = {"lstm.w_ih", "lstm.w_hh", "lstm.b_ih", "lstm.b_hh",
                                    "ff1.w",     "ff1.b",     "ff2.w",     "ff2.b",
                                    "out.w",     "out.b"};

void append_number(std::string& out, double value) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.9g", value);
    out += buf;
}

[[noreturn]] void fail(const std::string& source, const std::string& problem) {
    throw ControllerError("lstm model '" + source + "': " + problem);
}

/// Splits one line on blanks.
std::vector<std::string> tokens_of(std::string_view line) {
    std::vector<std::string> out;
    std::size_t i = 0;
    while (i < line.size()) {
        while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
        std::size_t j = i;
        while (j < line.size() && line[j] != ' ' && line[j] != '\t' && line[j] != '\r') ++j;
        if (j > i) out.emplace_back(line.substr(i, j - i));
        i = j;
    }
    return out;
}

class Parser {
public:
    Parser(std::string_view text, const std::string& source) : text_(text), source_(source) {}

    bool next_line(std::vector<std::string>& toks) {
        while (pos_ < text_.size()) {
            std::size_t end = text_.find('\n', pos_);
            if (end == std::string_view::npos) end = text_.size();
            std::string_view line = text_.substr(pos_, end - pos_);
            pos_ = end + 1;
            ++line_no_;
            toks = tokens_of(line);
            if (toks.empty() || toks[0][0] == '#') continue;
            return true;
        }
        return false;
    }

    [[noreturn]] void error(const std::string& problem) const {
        fail(source_, "line " + std::to_string(line_no_) + ": " + problem);
    }

    double number(const std::string& tok) const {
        errno = 0;
        char* end = nullptr;
        const double value = std::strtod(tok.c_str(), &end);
        if (end == tok.c_str() || *end != '\0' || errno == ERANGE || !std::isfinite(value))
            error("not a finite number '" + tok + "'");
        return value;
    }

    int integer(const std::string& tok) const {
        const double value = number(tok);
        if (value != std::floor(value) || value < 0 || value > 1e6)
            error("not a dimension '" + tok + "'");
        return static_cast<int>(value);
    }

    std::vector<float> numbers(const std::vector<std::string>& toks, std::size_t first,
                               std::size_t count) const {
        if (toks.size() != first + count)
            error("'" + toks[0] + "' needs " + std::to_string(count) + " numbers, has " +
                  std::to_string(toks.size() - first));
        std::vector<float> out;
        for (std::size_t i = first; i < toks.size(); ++i) out.push_back(single(toks[i]));
        return out;
    }

    /// A number that must stay finite as float32 (a weight of 1e39 is finite in double only).
    float single(const std::string& tok) const {
        const float value = static_cast<float>(number(tok));
        if (!std::isfinite(value)) error("'" + tok + "' is not finite as a 32-bit float");
        return value;
    }

private:
    std::string_view text_;
    const std::string& source_;
    std::size_t pos_ = 0;
    int line_no_ = 0;
};

void expect_dims(const LstmModelData& d, const std::string& name, int rows, int cols,
                 const std::string& source) {
    const auto it = d.tensors.find(name);
    if (it == d.tensors.end()) fail(source, "missing tensor " + name);
    if (it->second.rows != rows || it->second.cols != cols)
        fail(source, "tensor " + name + " is " + std::to_string(it->second.rows) + "x" +
                         std::to_string(it->second.cols) + ", this build needs " +
                         std::to_string(rows) + "x" + std::to_string(cols));
}

}  // namespace

std::string format_lstm_model(const LstmModelData& d) {
    std::string out = "L2DM " + std::to_string(kLstmFormatVersion) + "\n";
    out += "# Learn2Drive LSTM SVO controller model; format: controller/lstm_model.h\n";
    out += "arch lstm inputs " + std::to_string(d.inputs) + " hidden " + std::to_string(d.hidden) +
           " ff " + std::to_string(d.ff1) + " " + std::to_string(d.ff2) + " outputs " +
           std::to_string(d.outputs) + "\n";
    out += "features";
    for (const auto& name : d.feature_names) out += " " + name;
    out += "\ndt_s ";
    append_number(out, d.dt_s);
    out += "\nenvelope ";
    append_number(out, d.envelope.a_min_mps2);
    out += " ";
    append_number(out, d.envelope.a_max0_mps2);
    out += " ";
    append_number(out, d.envelope.a_max_gain_mps2);
    out += "\nfeature_idm";
    for (double v : {d.feature_idm.a_max_mps2, d.feature_idm.b_mps2, d.feature_idm.s0_m, d.feature_idm.tau_s}) {
        out += " ";
        append_number(out, v);
    }
    out += "\nnorm_mean";
    for (float v : d.norm_mean) {
        out += " ";
        append_number(out, v);
    }
    out += "\nnorm_std";
    for (float v : d.norm_std) {
        out += " ";
        append_number(out, v);
    }
    out += "\n";
    for (const auto& [key, value] : d.meta) out += "meta " + key + " " + value + "\n";
    for (const auto& [name, t] : d.tensors) {
        out += "tensor " + name + " " + std::to_string(t.rows) + " " + std::to_string(t.cols) + "\n";
        for (int r = 0; r < t.rows; ++r) {
            for (int c = 0; c < t.cols; ++c) {
                if (c > 0) out += " ";
                const std::size_t k = static_cast<std::size_t>(r) * t.cols + c;
                append_number(out, k < t.values.size() ? t.values[k] : 0.0f);
            }
            out += "\n";
        }
    }
    char buf[64];
    std::snprintf(buf, sizeof buf, "checksum fnv1a64 %016llx\n",
                  static_cast<unsigned long long>(fnv1a64(out)));
    return out + buf;
}

namespace {

/// Steps 1 and 2 of parse_lstm_model: the magic line and version, then the checksum over everything
/// before the checksum line (truncation, corruption). Returns that content.
std::string_view checked_content(std::string_view text, const std::string& source) {
    // Magic and version, before anything else, so a newer file says so.
    const std::size_t first_end = text.find('\n');
    const std::vector<std::string> head = tokens_of(text.substr(0, first_end));
    if (head.size() != 2 || head[0] != "L2DM") fail(source, "not an L2DM model file (bad first line)");
    if (head[1] != std::to_string(kLstmFormatVersion))
        fail(source, "unknown format version '" + head[1] + "' (this build reads version " +
                         std::to_string(kLstmFormatVersion) + ")");
    // Checksum over everything before the checksum line: catches truncation and corruption.
    const std::size_t cs = text.rfind("\nchecksum ");
    if (cs == std::string_view::npos) fail(source, "truncated: no checksum line at the end");
    std::string_view cs_line = text.substr(cs + 1);
    if (!cs_line.empty() && cs_line.back() == '\n') cs_line.remove_suffix(1);
    if (cs_line.find('\n') != std::string_view::npos) fail(source, "content after the checksum line");
    const std::vector<std::string> cs_toks = tokens_of(cs_line);
    if (cs_toks.size() != 3 || cs_toks[1] != "fnv1a64" || cs_toks[2].size() != 16)
        fail(source, "malformed checksum line");
    char buf[32];
    std::snprintf(buf, sizeof buf, "%016llx",
                  static_cast<unsigned long long>(fnv1a64(text.substr(0, cs + 1))));
    if (cs_toks[2] != buf)
        fail(source, std::string("checksum mismatch (file says ") + cs_toks[2] + ", content has " +
                         buf + "): the file is corrupt or was edited");
    return text.substr(0, cs + 1);
}

/// A "tensor NAME ROWS COLS" line (toks) and its ROWS lines of COLS float32 values into d.tensors.
void read_tensor(Parser& p, const std::vector<std::string>& toks, LstmModelData& d) {
    if (toks.size() != 4) p.error("malformed tensor line");
    LstmModelData::Tensor t;
    t.rows = p.integer(toks[2]);
    t.cols = p.integer(toks[3]);
    const std::string name = toks[1];
    for (int r = 0; r < t.rows; ++r) {
        std::vector<std::string> row;
        if (!p.next_line(row) || row[0] == "tensor" || row[0] == "meta")
            p.error("tensor " + name + ": missing row " + std::to_string(r));
        if (row.size() != static_cast<std::size_t>(t.cols))
            p.error("tensor " + name + ": row " + std::to_string(r) + " has " +
                    std::to_string(row.size()) + " values, expected " + std::to_string(t.cols));
        for (const auto& tok : row) t.values.push_back(p.single(tok));
    }
    if (!d.tensors.emplace(name, std::move(t)).second) p.error("duplicate tensor " + name);
}

/// Step 3: the keyed lines of the checked content; every required key present.
LstmModelData read_content(std::string_view content, const std::string& source) {
    LstmModelData d;
    Parser p(content, source);
    std::vector<std::string> toks;
    p.next_line(toks);  // the magic line
    bool have_arch = false, have_features = false, have_dt = false, have_env = false, have_idm = false;
    while (p.next_line(toks)) {
        const std::string& key = toks[0];
        if (key == "arch") {
            if (toks.size() != 11 || toks[1] != "lstm" || toks[2] != "inputs" || toks[4] != "hidden" ||
                toks[6] != "ff" || toks[9] != "outputs")
                p.error("malformed arch line");
            d.inputs = p.integer(toks[3]);
            d.hidden = p.integer(toks[5]);
            d.ff1 = p.integer(toks[7]);
            d.ff2 = p.integer(toks[8]);
            d.outputs = p.integer(toks[10]);
            have_arch = true;
        } else if (key == "features") {
            d.feature_names.assign(toks.begin() + 1, toks.end());
            have_features = true;
        } else if (key == "dt_s") {
            if (toks.size() != 2) p.error("'dt_s' needs 1 number");
            d.dt_s = p.number(toks[1]);
            have_dt = true;
        } else if (key == "envelope") {
            if (toks.size() != 4) p.error("'envelope' needs 3 numbers");
            d.envelope = {p.number(toks[1]), p.number(toks[2]), p.number(toks[3])};
            have_env = true;
        } else if (key == "feature_idm") {
            if (toks.size() != 5) p.error("'feature_idm' needs 4 numbers (a_max_mps2 b_mps2 s0_m tau_s)");
            d.feature_idm.a_max_mps2 = p.number(toks[1]);
            d.feature_idm.b_mps2 = p.number(toks[2]);
            d.feature_idm.s0_m = p.number(toks[3]);
            d.feature_idm.tau_s = p.number(toks[4]);
            have_idm = true;
        } else if (key == "norm_mean") {
            d.norm_mean = p.numbers(toks, 1, toks.size() - 1);
        } else if (key == "norm_std") {
            d.norm_std = p.numbers(toks, 1, toks.size() - 1);
        } else if (key == "meta") {
            if (toks.size() < 2) p.error("meta line without a key");
            std::string value;
            for (std::size_t i = 2; i < toks.size(); ++i) value += (i > 2 ? " " : "") + toks[i];
            d.meta.emplace_back(toks[1], value);
        } else if (key == "tensor") {
            read_tensor(p, toks, d);
        } else {
            p.error("unknown key '" + key + "'");
        }
    }
    if (!have_arch) fail(source, "missing arch line");
    if (!have_features) fail(source, "missing features line");
    if (!have_dt) fail(source, "missing dt_s line");
    if (!have_env) fail(source, "missing envelope line");
    if (!have_idm) fail(source, "missing feature_idm line");
    try {
        validate(d.feature_idm);
    } catch (const std::exception& e) {
        fail(source, std::string("feature_idm: ") + e.what());
    }

    return d;
}

/// Step 4: the dimensions, feature names, normalisation, step and envelope this build was compiled for.
void check_model(const LstmModelData& d, const std::string& source) {
    if (d.inputs != kLstmInputs || d.hidden != kLstmHidden || d.ff1 != kLstmFf || d.ff2 != kLstmFf ||
        d.outputs != 1) {
        std::ostringstream msg;
        msg << "wrong dimensions: file has inputs " << d.inputs << " hidden " << d.hidden << " ff "
            << d.ff1 << " " << d.ff2 << " outputs " << d.outputs << ", this build needs inputs "
            << kLstmInputs << " hidden " << kLstmHidden << " ff " << kLstmFf << " " << kLstmFf
            << " outputs 1";
        fail(source, msg.str());
    }
    if (d.feature_names.size() != kLstmInputs) fail(source, "features line must list 10 names");
    for (int i = 0; i < kLstmInputs; ++i)
        if (d.feature_names[i] != kLstmFeatureNames[i])
            fail(source, "feature " + std::to_string(i) + " is '" + d.feature_names[i] +
                             "', this build computes '" + kLstmFeatureNames[i] + "'");
    if (d.norm_mean.size() != kLstmInputs || d.norm_std.size() != kLstmInputs)
        fail(source, "norm_mean and norm_std need 10 numbers each");
    for (float s : d.norm_std)
        if (!(s >= std::numeric_limits<float>::min()))
            fail(source, "norm_std values must be > 0 and not denormal (below 1.2e-38)");
    if (!(d.dt_s > 0.0)) fail(source, "dt_s must be > 0");
    const LstmEnvelope& e = d.envelope;
    constexpr double kTol = 1e-9;  // numbers are written with 9 significant digits
    if (!(e.a_min_mps2 >= kLstmAccelFloorMps2 - kTol && e.a_min_mps2 < 0.0 && e.a_max0_mps2 > 0.0 &&
          e.a_max_gain_mps2 >= 0.0) || e.a_max0_mps2 + e.a_max_gain_mps2 > kLstmAccelCeilMps2 + kTol)
        fail(source, "envelope must satisfy -4.5 <= a_min < 0 < a_max0, gain >= 0, a_max0 + gain <= 2.5 (m/s^2)");
    expect_dims(d, "lstm.w_ih", kLstmGates, kLstmInputs, source);
    expect_dims(d, "lstm.w_hh", kLstmGates, kLstmHidden, source);
    expect_dims(d, "lstm.b_ih", kLstmGates, 1, source);
    expect_dims(d, "lstm.b_hh", kLstmGates, 1, source);
    expect_dims(d, "ff1.w", kLstmFf, kLstmHidden, source);
    expect_dims(d, "ff1.b", kLstmFf, 1, source);
    expect_dims(d, "ff2.w", kLstmFf, kLstmFf, source);
    expect_dims(d, "ff2.b", kLstmFf, 1, source);
    expect_dims(d, "out.w", 1, kLstmFf, source);
    expect_dims(d, "out.b", 1, 1, source);
    if (d.tensors.size() != std::size(kTensorOrder)) fail(source, "unexpected extra tensors");
}

}  // namespace

LstmModelData parse_lstm_model(std::string_view text, const std::string& source) {
    // 1. magic and version (before anything else, so a newer file says so), 2. checksum, 3. content,
    // 4. what this build can run.
    LstmModelData d = read_content(checked_content(text, source), source);
    check_model(d, source);
    return d;
}

namespace {
void pack(const LstmModelData::Tensor& t, int block, int col_offset, int total_cols, float* out) {
    detail::pack_lstm_panels(t.values.data(), t.rows, t.cols, block, col_offset, total_cols, out);
}
void copy_vector(const LstmModelData::Tensor& t, float* out) { std::copy(t.values.begin(), t.values.end(), out); }
}  // namespace

LstmNetwork::LstmNetwork(const LstmModelData& d)
    : dt_s_(d.dt_s), envelope_(d.envelope), feature_idm_(d.feature_idm) {
    using namespace detail;
    static_assert(kLstmKernelInputs == kLstmInputs && kLstmKernelHidden == kLstmHidden && kLstmKernelFf == kLstmFf);
    LstmKernelWeights& w = weights_;
    pack(d.tensors.at("lstm.w_ih"), kLstmKernelBlockRows, 0, kLstmKernelGateCols, w.w_gates);
    pack(d.tensors.at("lstm.w_hh"), kLstmKernelBlockRows, kLstmInputs, kLstmKernelGateCols, w.w_gates);
    const auto& b_ih = d.tensors.at("lstm.b_ih").values;
    const auto& b_hh = d.tensors.at("lstm.b_hh").values;
    for (std::size_t r = 0; r < static_cast<std::size_t>(kLstmGates); ++r) w.b_gates[r] = b_ih[r] + b_hh[r];
    pack(d.tensors.at("ff1.w"), kLstmFf, 0, kLstmHidden, w.w1);
    copy_vector(d.tensors.at("ff1.b"), w.b1);
    pack(d.tensors.at("ff2.w"), kLstmFf, 0, kLstmFf, w.w2);
    copy_vector(d.tensors.at("ff2.b"), w.b2);
    copy_vector(d.tensors.at("out.w"), w.w_out);
    w.b_out = d.tensors.at("out.b").values[0];
    select_lstm_kernel(w);
    for (int i = 0; i < kLstmInputs; ++i) {
        mean_(i) = d.norm_mean[static_cast<std::size_t>(i)];
        inv_std_(i) = 1.0f / d.norm_std[static_cast<std::size_t>(i)];
    }
}

namespace {

/// The text of a model file, read as a bounded regular file; errors in the loader's message form.
std::string read_model_text(const std::string& path) {
    try {
        return read_regular_file(path, kMaxModelFileBytes, "model file");
    } catch (const InputError& e) {
        // "<path>: <problem>" -> "lstm model '<path>': <problem>", the loader's one message form.
        std::string problem = e.what();
        if (problem.rfind(path + ": ", 0) == 0) problem.erase(0, path.size() + 2);
        if (problem.rfind("cannot open", 0) == 0) problem = "cannot open the file: " + problem.substr(problem.find(": ") + 2);
        fail(path, problem);
    }
}

}  // namespace

LstmNetwork LstmNetwork::load(const std::string& path) {
    return LstmNetwork(parse_lstm_model(read_model_text(path), path));
}

std::shared_ptr<const LstmNetwork> LstmNetwork::load_shared(const std::string& path) {
    const std::string text = read_model_text(path);
    static std::mutex mutex;
    static std::string last_path, last_text;
    static std::shared_ptr<const LstmNetwork> last;
    {
        const std::lock_guard<std::mutex> lock(mutex);
        if (last && path == last_path && text == last_text) return last;
    }
    auto network = std::make_shared<const LstmNetwork>(parse_lstm_model(text, path));
    const std::lock_guard<std::mutex> lock(mutex);
    last_path = path;
    last_text = text;
    last = network;
    return network;
}

float LstmNetwork::step_normalised(const Eigen::Matrix<float, kLstmInputs, 1>& x,
                                   LstmState& state) const {
    return detail::lstm_kernel_step(weights_, x.data(), state.h.data(), state.c.data());
}

double LstmNetwork::envelope_acceleration_mps2(float z_out, const LstmPhiTerms& phi) const {
    return lstm_envelope_acceleration_mps2(static_cast<double>(z_out), envelope_.upper_from_sin_mps2(phi.sin_phi),
                                           envelope_.lower_mps2(phi.phi_rad));
}

double LstmNetwork::step(const Observation& obs, const LstmPhiTerms& phi, LstmState& state) const {
    float raw[kLstmInputs];
    lstm_features(obs, phi, feature_idm_, raw);
    Eigen::Matrix<float, kLstmInputs, 1> x;
    for (int i = 0; i < kLstmInputs; ++i) x(i) = (raw[i] - mean_(i)) * inv_std_(i);
    return envelope_acceleration_mps2(step_normalised(x, state), phi);
}

}  // namespace l2d
