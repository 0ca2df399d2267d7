#include "tools/data/following_record.h"

#include <cmath>

namespace l2d::data {

void fill_leader_position(FollowingRecord& r) {
    r.leader_rear_m.assign(r.size(), 0.0);
    double x_m = 0.0;
    for (std::size_t i = 0; i < r.size(); ++i) {
        if (i > 0) x_m += 0.5 * (r.speed_mps[i - 1] + r.speed_mps[i]) * r.dt_s;
        r.leader_rear_m[i] = x_m + r.gap_m[i];
    }
}

std::size_t sample_count(const std::vector<FollowingRecord>& records) {
    std::size_t n = 0;
    for (const auto& r : records) n += r.size();
    return n;
}

namespace {
bool long_enough(const FollowingRecord& r) {
    return r.size() >= 2 && r.time_s.back() - r.time_s.front() >= kMinRecordDuration_s - 1e-9;
}

void keep_if_long(FollowingRecord&& r, std::vector<FollowingRecord>& out) {
    if (!long_enough(r)) return;
    fill_leader_position(r);
    out.push_back(std::move(r));
}

/// Leader speed at time t, or NaN when the leader has no sample there.
double leader_speed_at(const VehicleTrajectory& leader, double t_s) {
    for (const auto& seg : leader.segments) {
        if (t_s < seg.t_begin_s() - 0.25 * seg.dt_s || t_s > seg.t_end_s() + 0.25 * seg.dt_s) continue;
        const auto i = static_cast<std::size_t>(std::llround((t_s - seg.t_begin_s()) / seg.dt_s));
        if (i < seg.size() && std::abs(seg.time_s[i] - t_s) <= 0.25 * seg.dt_s) return seg.speed_mps[i];
    }
    return std::nan("");
}
}  // namespace

std::vector<FollowingRecord> following_records(const Dataset& data, const std::string& follower_id,
                                               double t_begin_s, double t_end_s) {
    std::vector<FollowingRecord> out;
    const auto& follower = data.at(follower_id);
    for (const auto& seg : follower.segments) {
        if (seg.leader_id.empty()) continue;
        const auto* leader = data.find(seg.leader_id);
        if (!leader) continue;
        FollowingRecord rec;
        rec.dt_s = seg.dt_s;
        for (std::size_t i = 0; i < seg.size(); ++i) {
            const double t = seg.time_s[i];
            const double vl = (t >= t_begin_s && t <= t_end_s) ? leader_speed_at(*leader, t) : std::nan("");
            if (std::isnan(vl)) {
                keep_if_long(std::move(rec), out);
                rec = FollowingRecord{};
                rec.dt_s = seg.dt_s;
                continue;
            }
            rec.time_s.push_back(t);
            rec.gap_m.push_back(seg.gap_m[i]);
            rec.speed_mps.push_back(seg.speed_mps[i]);
            rec.leader_speed_mps.push_back(vl);
        }
        keep_if_long(std::move(rec), out);
    }
    return out;
}

std::pair<std::vector<FollowingRecord>, std::vector<FollowingRecord>> split_chronologically(
    const std::vector<FollowingRecord>& records, double fraction) {
    std::pair<std::vector<FollowingRecord>, std::vector<FollowingRecord>> out;
    if (records.empty()) return out;
    const double t_first = records.front().time_s.front();
    const double t_last = records.back().time_s.back();
    const double t_split = t_first + fraction * (t_last - t_first);
    for (const auto& r : records) {
        FollowingRecord before, after;
        before.dt_s = after.dt_s = r.dt_s;
        for (std::size_t i = 0; i < r.size(); ++i) {
            auto& part = r.time_s[i] < t_split ? before : after;
            part.time_s.push_back(r.time_s[i]);
            part.gap_m.push_back(r.gap_m[i]);
            part.speed_mps.push_back(r.speed_mps[i]);
            part.leader_speed_mps.push_back(r.leader_speed_mps[i]);
        }
        keep_if_long(std::move(before), out.first);
        keep_if_long(std::move(after), out.second);
    }
    return out;
}

}  // namespace l2d::data
