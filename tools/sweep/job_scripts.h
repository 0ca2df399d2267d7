// Job scripts that run a sweep beyond one machine, one grid point per task, each task calling
//     learn2drive sweep --grid GRID --out DIR --point INDEX
// (which runs point INDEX into DIR/points/<id>/ atomically and skips it when already done).
#pragma once

#include <cstddef>
#include <string>

namespace l2d::sweep {

struct JobScriptSpec {
    std::string learn2drive;  ///< absolute path of the executable
    std::string grid;         ///< absolute path of the grid file (the copy in DIR)
    std::string out_dir;      ///< absolute path of DIR
    std::string work_dir;     ///< the directory the tasks run in (relative paths in the grid)
    std::size_t points = 0;
    int parallel_jobs = 0;    ///< GNU parallel -j (0 = its default, one per core)
};

/// A Slurm batch script: `#SBATCH --array=0-(N-1)`, one task per point by $SLURM_ARRAY_TASK_ID.
std::string slurm_script(const JobScriptSpec& spec);
/// A shell script feeding the indices to GNU parallel, then merging.
std::string parallel_script(const JobScriptSpec& spec);

/// `s` quoted for a POSIX shell.
std::string shell_quote(const std::string& s);

}  // namespace l2d::sweep
