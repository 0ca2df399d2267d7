// The per-vehicle tables of the seed paper: for each metric one table with a row per vehicle and,
// per phi, the value and its % change against the first phi (phi = 0):
//     | vehicle | role | phi = 0 | phi = pi/4 | change | phi = pi/2 | change |
// Read from a merged results table (merge.h) with the columns `vehicles` and `phi`.
#pragma once

#include "common/csv.h"

#include <string>
#include <vector>

namespace l2d::sweep {

struct PaperMetric {
    std::string column;  ///< summary.csv column
    std::string title;   ///< with its unit
    int decimals;
};

/// Mean speed, energy indicator, mean time headway, minimum gap.
const std::vector<PaperMetric>& paper_metrics();

struct PaperTableQuery {
    std::string vehicles;              ///< value of the `vehicles` column
    std::vector<std::string> phis;     ///< values of the `phi` column; the first is the reference
};

/// Markdown: a heading per metric and its table.
std::string paper_tables_markdown(const CsvTable& merged, const PaperTableQuery& query);
/// CSV: metric,vehicle,role, then per phi: phi=<v>, and (after the first) change_pct_phi=<v>.
std::string paper_tables_csv(const CsvTable& merged, const PaperTableQuery& query);

/// % change of `value` against `reference` as text ("+55.4 %"), "n/a" when undefined.
std::string percent_change_text(const std::string& value, const std::string& reference);

}  // namespace l2d::sweep
