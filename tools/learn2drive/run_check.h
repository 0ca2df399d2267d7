// Checking a `learn2drive run` before it runs. The commands that run many (sweep,
// platoon-benchmark, reproduce, ring-benchmark) check every run's options in this process before
// the first one starts, so that a value `run` refuses is one message, exit 2 and nothing written,
// not a failed run per point with tables of nothing (a break-it review: platoon-benchmark
// --duration 0.02, below one step, failed every run with exit 1 and wrote empty tables; reproduce
// --duration 500, beyond the 319.9 s lead profile, ran all 13 points to fail them).
#pragma once

#include "tools/sweep/grid.h"

#include <filesystem>
#include <string>
#include <vector>

namespace l2d::cli {

/// Checks the run `learn2drive run --config FILE --out OUT_DIR` would make with `config_text` as
/// FILE's contents, as far as run checks before it writes or starts anything: the options and
/// their ranges, the files it reads (lead profiles, parameter files, a sumocfg and its route
/// files), the scenario, the controller and its parameters. Throws the InputError run would
/// report (parse errors name `label` in place of the file); reads files, writes none.
void check_run_config(const std::string& config_text, const std::string& label, const std::string& out_dir);

/// check_run_config for each distinct point (by its point.cfg text) of `points`, which a command
/// runs into out_dir/points/<id>/: throws the InputError of the first a run would refuse,
/// unchanged (the run's options are the command's own: "--duration: ..."). Not for `sweep`,
/// whose other points run when one grid value is refused (cmd_sweep.cpp): it uses
/// check_some_point_runs.
void check_points(const std::vector<sweep::Point>& points, const std::filesystem::path& out_dir);

/// Up to kMaxPointsChecked points in grid order (distinct point.cfg texts), stopping at the first
/// that run would take: when every point of a grid of at most that many would be refused, throws
/// InputError "GRID: no point of the grid would run (e.g. point 0 (<id>): <run's message>)" before
/// anything is written (a break-it review: `engine = eulr` over six seeds started six runs, printed
/// six messages and wrote twelve failure records; `--emit slurm` emitted the array). A grid where
/// some points run keeps its way: those run, the refused ones fail with their record.
inline constexpr std::size_t kMaxPointsChecked = 256;
void check_some_point_runs(const std::vector<sweep::Point>& points, const std::string& grid_label,
                           const std::filesystem::path& out_dir);

}  // namespace l2d::cli
