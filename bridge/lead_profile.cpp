#include "bridge/lead_profile.h"

#include "common/csv.h"
#include "common/format.h"
#include "common/input_file.h"

#include <algorithm>
#include <cmath>

namespace l2d {

namespace {
const std::vector<std::string> kHeader = {"t_s", "speed_mps"};
}  // namespace

LeadProfile LeadProfile::load(const std::string& path) {
    return parse(read_regular_file(path, kMaxSmallCsvBytes, "lead profile"), path);
}

LeadProfile LeadProfile::parse(const std::string& text, const std::string& path) {
    const NumericTable table = parse_numeric_csv(text, path, kHeader);
    if (table.rows.size() < 2) throw InputError(path + ": needs at least two samples");
    if (table.rows.size() > kMaxLeadProfileSamples)
        throw InputError(path + ": " + std::to_string(table.rows.size()) + " samples, more than the limit of " +
                         std::to_string(kMaxLeadProfileSamples));
    std::vector<double> t, v;
    t.reserve(table.rows.size());
    v.reserve(table.rows.size());
    for (std::size_t i = 0; i < table.rows.size(); ++i) {
        const auto& row = table.rows[i];
        const std::string where = path + ":" + std::to_string(table.line_numbers[i]) + ": ";
        if (!t.empty() && !(row[0] > t.back()))
            throw InputError(where + "time t_s is not increasing (" + format_number(row[0]) +
                             " after " + format_number(t.back()) + ")");
        if (row[1] < 0.0) throw InputError(where + "negative speed " + format_number(row[1]));
        if (row[1] > kMaxLeadSpeedMps)
            throw InputError(where + "speed " + format_number(row[1]) + " m/s is above the plausible maximum of " +
                             format_number(kMaxLeadSpeedMps) + " m/s");
        if (std::abs(row[0]) > kMaxLeadProfileTimeS)
            throw InputError(where + "time " + format_number(row[0]) + " s is outside +-" +
                             format_number(kMaxLeadProfileTimeS) + " s");
        t.push_back(row[0]);
        v.push_back(row[1]);
    }
    if (t.back() - t.front() > kMaxLeadProfileDurationS)
        throw InputError(path + ": the profile lasts " + format_number(t.back() - t.front()) + " s, more than the limit of " +
                         format_number(kMaxLeadProfileDurationS) + " s");
    return LeadProfile(std::move(t), std::move(v), path);
}

LeadProfile::LeadProfile(std::vector<double> t_s, std::vector<double> speed_mps, std::string source)
    : t_s_(std::move(t_s)), speed_mps_(std::move(speed_mps)), source_(std::move(source)) {
    const double t0 = t_s_.front();
    for (double& t : t_s_) t -= t0;  // the profile's clock starts at 0
}

double LeadProfile::speed_mps(double t_s) const {
    if (t_s <= 0.0) return speed_mps_.front();
    if (t_s >= t_s_.back()) return speed_mps_.back();
    if (cursor_ + 1 >= t_s_.size() || t_s_[cursor_] > t_s) cursor_ = 0;
    while (t_s_[cursor_ + 1] < t_s) ++cursor_;
    const double t0 = t_s_[cursor_], t1 = t_s_[cursor_ + 1];
    const double w = (t_s - t0) / (t1 - t0);
    return speed_mps_[cursor_] + w * (speed_mps_[cursor_ + 1] - speed_mps_[cursor_]);
}

double LeadProfile::distance_m() const {
    double d = 0.0;
    for (std::size_t i = 1; i < t_s_.size(); ++i)
        d += 0.5 * (speed_mps_[i] + speed_mps_[i - 1]) * (t_s_[i] - t_s_[i - 1]);
    return d;
}

double LeadProfile::max_speed_mps() const {
    return *std::max_element(speed_mps_.begin(), speed_mps_.end());
}

}  // namespace l2d
