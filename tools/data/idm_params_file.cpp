#include "tools/data/idm_params_file.h"

#include "common/format.h"

#include <sstream>

namespace l2d::data {

std::string format_idm_params_csv(const std::vector<std::string>& comments, const std::vector<IdmParamsRow>& rows) {
    std::ostringstream out;
    for (const auto& c : comments) out << "# " << c << '\n';
    out << kIdmParamsHeader << '\n';
    for (const auto& r : rows) {
        const auto& p = r.params;
        out << r.vehicle << ',' << format_fixed(p.v0_mps, 4) << ',' << format_fixed(p.a_max_mps2, 4) << ',' << format_fixed(p.b_mps2, 4)
            << ',' << format_fixed(p.s0_m, 4) << ',' << format_fixed(p.tau_s, 4) << ',' << format_fixed(p.delta, 4) << '\n';
    }
    return out.str();
}

std::string format_calibration_table(const std::vector<CalibrationTableRow>& rows) {
    std::ostringstream out;
    out << "| veh | data vehicle | v0 | a_max | b | s0 | tau | delta | spacing RMSE (m) | held-out RMSE (m) "
           "| default IDM RMSE fit / held-out (m) | fit / held-out (s) |\n"
        << "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& r : rows) {
        const auto& p = r.params;
        out << "| " << r.vehicle << " | " << r.data_vehicle << " | " << format_fixed(p.v0_mps, 2) << " | "
            << format_fixed(p.a_max_mps2, 2) << " | " << format_fixed(p.b_mps2, 2) << " | " << format_fixed(p.s0_m, 2) << " | "
            << format_fixed(p.tau_s, 2) << " | " << format_fixed(p.delta, 2) << " | " << format_fixed(r.fit_rmse_m, 2) << " | "
            << format_fixed(r.holdout_rmse_m, 2) << " | " << format_fixed(r.default_fit_rmse_m, 2) << " / "
            << format_fixed(r.default_holdout_rmse_m, 2) << " | " << format_fixed(r.fit_s, 1) << " / " << format_fixed(r.holdout_s, 1)
            << " |\n";
    }
    return out.str();
}

}  // namespace l2d::data
