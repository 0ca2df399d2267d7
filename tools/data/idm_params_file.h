// Output of `learn2drive calibrate`: the parameter file read by `run --idm-params` and the
// Markdown table in the seed paper's layout.
// Parameter file: '#' comment lines (provenance), then exactly the header
//   vehicle,v0_mps,a_max_mps2,b_mps2,s0_m,tau_s,delta
// and one row per platoon vehicle id (v2, v3, ...) or `*` (default for every other vehicle).
#pragma once

#include "controller/idm.h"

#include <string>
#include <vector>

namespace l2d::data {

inline constexpr const char* kIdmParamsHeader = "vehicle,v0_mps,a_max_mps2,b_mps2,s0_m,tau_s,delta";

struct IdmParamsRow {
    std::string vehicle;  ///< "v3", ... or "*"
    IdmParams params;
};

/// comments: lines without the leading "# ". Numbers with 4 decimals.
std::string format_idm_params_csv(const std::vector<std::string>& comments, const std::vector<IdmParamsRow>& rows);

struct CalibrationTableRow {
    std::string vehicle;       ///< platoon id, e.g. "v3"
    std::string data_vehicle;  ///< vehicle number in the data file
    IdmParams params;
    double fit_rmse_m = 0.0;
    double holdout_rmse_m = 0.0;
    double default_fit_rmse_m = 0.0;
    double default_holdout_rmse_m = 0.0;
    double fit_s = 0.0;      ///< seconds of data fitted
    double holdout_s = 0.0;  ///< seconds of data held out
};

/// | vehicle | v0 | a_max | b | s0 | tau | delta | spacing RMSE (m) | held-out RMSE | default IDM ... |
std::string format_calibration_table(const std::vector<CalibrationTableRow>& rows);

}  // namespace l2d::data
