#include "tools/data/platoon_roles.h"

#include "tools/data/data_error.h"

#include <algorithm>
#include <charconv>

namespace l2d::data {

namespace {
/// Follower of leader_id with most samples behind it, or "".
std::string follower_of(const Dataset& data, const std::string& leader_id) {
    std::string best;
    std::size_t best_n = 0;
    for (const auto& v : data.vehicles) {
        std::size_t n = 0;
        for (const auto& s : v.segments)
            if (s.leader_id == leader_id) n += s.size();
        if (n > best_n) {
            best_n = n;
            best = v.vehicle_id;
        }
    }
    return best;
}

bool numeric_less(const std::string& a, const std::string& b) {
    long x = 0, y = 0;
    const bool ax = std::from_chars(a.data(), a.data() + a.size(), x).ec == std::errc();
    const bool by = std::from_chars(b.data(), b.data() + b.size(), y).ec == std::errc();
    if (ax && by) return x < y;
    return false;  // keep file order for non-numeric ids (stable sort)
}
}  // namespace

std::string platoon_name(std::size_t position) { return "v" + std::to_string(position + 1); }

std::vector<std::string> platoon_chain(const Dataset& data, const std::string& lead_id, std::size_t size) {
    std::string lead = lead_id;
    if (lead.empty()) {
        std::vector<std::string> ids;
        for (const auto& v : data.vehicles)
            if (!v.segments.empty()) ids.push_back(v.vehicle_id);
        std::stable_sort(ids.begin(), ids.end(), numeric_less);
        for (const auto& id : ids)
            if (!follower_of(data, id).empty()) {
                lead = id;
                break;
            }
        if (lead.empty()) throw DataError::at(data.source_path, 0, "no vehicle with a measured follower");
    } else {
        data.at(lead);  // throws for an unknown id
    }
    std::vector<std::string> chain{lead};
    while (chain.size() < size) {
        const std::string next = follower_of(data, chain.back());
        if (next.empty() || std::find(chain.begin(), chain.end(), next) != chain.end())
            throw DataError::at(data.source_path, 0,
                                "platoon from lead " + lead + " has only " + std::to_string(chain.size()) +
                                    " vehicles with data (vehicle " + chain.back() +
                                    " has no measured follower), " + std::to_string(size) + " requested");
        chain.push_back(next);
    }
    return chain;
}

}  // namespace l2d::data
