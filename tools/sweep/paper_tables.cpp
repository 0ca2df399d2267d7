#include "tools/sweep/paper_tables.h"

#include "common/atomic_file.h"
#include "common/format.h"

#include <cmath>
#include <cstdio>
#include <map>
#include <optional>

namespace l2d::sweep {
namespace {

std::optional<double> number(const std::string& s) {
    if (s.empty()) return std::nullopt;
    return parse_finite(s);
}

std::string fixed(const std::string& s, int decimals) {
    const auto x = number(s);
    if (!x) return "–";
    return format_fixed(*x, decimals);
}

std::optional<double> change_pct(const std::string& value, const std::string& reference) {
    const auto v = number(value), r = number(reference);
    if (!v || !r || std::fabs(*r) < 1e-12) return std::nullopt;
    return (*v - *r) / std::fabs(*r) * 100.0;
}

/// vehicle -> (role, metric column -> value) for each phi, vehicles in the first phi's order.
struct Selection {
    std::vector<std::string> vehicles;
    std::map<std::string, std::string> role;
    std::map<std::string, std::map<std::string, std::map<std::string, std::string>>> value;  // phi, vehicle, col
};

Selection select(const CsvTable& merged, const PaperTableQuery& q) {
    const int c_veh = merged.column("vehicles"), c_phi = merged.column("phi"), c_id = merged.column("vehicle"),
              c_role = merged.column("role");
    if (c_veh < 0 || c_phi < 0 || c_id < 0 || c_role < 0)
        throw InputError("paper tables: results need the columns vehicles, phi, vehicle, role");
    Selection s;
    for (const auto& row : merged.rows) {
        if (row[c_veh] != q.vehicles) continue;
        const std::string& phi = row[c_phi];
        const std::string& id = row[c_id];
        if (!q.phis.empty() && phi == q.phis.front() && !s.role.count(id)) {
            s.vehicles.push_back(id);
            s.role[id] = row[c_role];
        }
        for (std::size_t c = 0; c < merged.header.size(); ++c) s.value[phi][id][merged.header[c]] = row[c];
    }
    for (const auto& phi : q.phis)
        if (!s.value.count(phi))
            throw InputError("paper tables: no results for vehicles = " + q.vehicles + ", phi = " + phi);
    return s;
}

}  // namespace

const std::vector<PaperMetric>& paper_metrics() {
    static const std::vector<PaperMetric> m = {
        {"mean_speed_mps", "Mean speed (m/s)", 2},
        {"energy_indicator_m2ps4", "Energy indicator (m^2/s^4)", 3},
        {"mean_time_headway_s", "Mean time headway (s)", 2},
        {"min_gap_m", "Minimum gap (m)", 2},
    };
    return m;
}

std::string percent_change_text(const std::string& value, const std::string& reference) {
    const auto c = change_pct(value, reference);
    if (!c) return "n/a";
    char buf[32];
    std::snprintf(buf, sizeof buf, "%+.2f %%", *c);
    return buf;
}

std::string paper_tables_markdown(const CsvTable& merged, const PaperTableQuery& q) {
    const Selection s = select(merged, q);
    std::string out;
    for (const auto& m : paper_metrics()) {
        out += "#### " + m.title + ", " + q.vehicles + " vehicles\n\n| vehicle | role |";
        std::string rule = "|---|---|";
        for (std::size_t i = 0; i < q.phis.size(); ++i) {
            out += " phi = " + q.phis[i] + " |";
            rule += "---:|";
            if (i > 0) {
                out += " change vs phi = " + q.phis[0] + " |";
                rule += "---:|";
            }
        }
        out += "\n" + rule + "\n";
        for (const auto& v : s.vehicles) {
            out += "| " + v + " | " + s.role.at(v) + " |";
            const std::string ref = s.value.at(q.phis[0]).at(v).at(m.column);
            for (std::size_t i = 0; i < q.phis.size(); ++i) {
                const auto& by_vehicle = s.value.at(q.phis[i]);
                const std::string x = by_vehicle.count(v) ? by_vehicle.at(v).at(m.column) : "";
                out += " " + fixed(x, m.decimals) + " |";
                if (i > 0) out += " " + (number(x) ? percent_change_text(x, ref) : "n/a") + " |";
            }
            out += "\n";
        }
        out += "\n";
    }
    return out;
}

std::string paper_tables_csv(const CsvTable& merged, const PaperTableQuery& q) {
    const Selection s = select(merged, q);
    std::vector<std::string> header = {"metric", "vehicle", "role"};
    for (std::size_t i = 0; i < q.phis.size(); ++i) {
        header.push_back("phi=" + q.phis[i]);
        if (i > 0) header.push_back("change_pct_phi=" + q.phis[i]);
    }
    std::string out = csv_line(header);
    for (const auto& m : paper_metrics()) {
        for (const auto& v : s.vehicles) {
            std::vector<std::string> row = {m.column, v, s.role.at(v)};
            const std::string ref = s.value.at(q.phis[0]).at(v).at(m.column);
            for (std::size_t i = 0; i < q.phis.size(); ++i) {
                const auto& by_vehicle = s.value.at(q.phis[i]);
                const std::string x = by_vehicle.count(v) ? by_vehicle.at(v).at(m.column) : "";
                row.push_back(x);
                if (i > 0) {
                    const auto c = change_pct(x, ref);
                    row.push_back(c ? format_fixed(*c, 4) : "");
                }
            }
            out += csv_line(row);
        }
    }
    return out;
}

}  // namespace l2d::sweep
