// Job scripts that run a sweep beyond one machine, one grid point per task, each task calling
//     learn2drive sweep --grid GRID --out DIR --point INDEX
// (which runs point INDEX into DIR/points/<id>/ atomically and skips it when already done).
//
// Slurm: Slurm refuses array indices at or above its MaxArraySize (default 1001), so a grid of N
// points is split into chunks of at most max_array points, each submitted as its own job array
// 0..(size-1) whose task runs point OFFSET + SLURM_ARRAY_TASK_ID (OFFSET = the batch script's first
// argument). Three files:
//   sweep.slurm         the array script; its #SBATCH --array covers the first chunk, so for
//                       N <= max_array `sbatch sweep.slurm` alone runs every point;
//   sweep-merge.slurm   one task: the merge into DIR/results.csv;
//   sweep-submit.sh     submits every chunk (`sbatch --array=0-(size-1)[%T] sweep.slurm OFFSET`),
//                       then the merge with --dependency=afterany on all of them. With a throttle
//                       (%T: at most T tasks of an array at once) each chunk also waits for the
//                       one before, so at most T tasks run at any time over the whole sweep.
//                       Its arguments are passed to every sbatch call (e.g. --qos=...) but
//                       --wait (-W), which goes to the merge's alone: every array is submitted at
//                       once, and the script returns when the merge has ended (a break-it review:
//                       with --wait on every sbatch, each array was submitted only once the one
//                       before had ended). Interrupts are ignored from the first sbatch until the
//                       merge is submitted, so that none leaves an array unsubmitted.
#pragma once

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace l2d::sweep {

struct JobScriptSpec {
    std::string learn2drive;  ///< absolute path of the executable the tasks run
    std::string grid;         ///< absolute path of the grid file (the copy in DIR)
    std::string out_dir;      ///< absolute path of DIR
    std::string work_dir;     ///< the directory the tasks run in (relative paths in the grid)
    std::size_t points = 0;
    int parallel_jobs = 0;    ///< GNU parallel -j (0 = its default, one per core)
};

/// Cluster settings of the Slurm scripts. Empty strings leave the cluster's defaults in place.
struct SlurmOptions {
    std::string time;                ///< #SBATCH --time (Slurm's formats: MM, MM:SS, HH:MM:SS, D-HH[:MM[:SS]])
    std::string mem;                 ///< #SBATCH --mem (e.g. 2G, 500M)
    std::string partition;           ///< #SBATCH --partition
    std::string account;             ///< #SBATCH --account
    std::vector<std::string> setup;  ///< shell lines run before each task (module load ..., source ...)
    std::size_t max_array = 1000;    ///< largest chunk (array size); >= 1
    int throttle = 0;                ///< %T: at most T tasks of an array at once; 0 = no limit
};

/// Throws InputError naming the option (--slurm-time, --slurm-mem, --slurm-partition,
/// --slurm-account, --slurm-setup, --slurm-max-array, --slurm-throttle) for a value Slurm or the
/// script would reject: a malformed time or memory size, blanks in a partition or account, a
/// set-up line with a line break or one bash cannot parse (`bash -n`, skipped when there is no
/// bash here), a chunk size below 1 or a negative throttle.
void validate(const SlurmOptions& options);

/// The chunks (offset, size) of `points` points in arrays of at most max_array: offsets 0,
/// max_array, 2 max_array, ...; sizes max_array except the last. No chunk for 0 points.
std::vector<std::pair<std::size_t, std::size_t>> slurm_chunks(std::size_t points, std::size_t max_array);

struct SlurmScripts {
    std::string array;   ///< sweep.slurm
    std::string merge;   ///< sweep-merge.slurm
    std::string submit;  ///< sweep-submit.sh
};
/// The three Slurm files (header comment) for `spec` with `options` (validated first).
SlurmScripts slurm_scripts(const JobScriptSpec& spec, const SlurmOptions& options);

/// A shell script feeding the indices to GNU parallel, then merging.
std::string parallel_script(const JobScriptSpec& spec);

/// `s` quoted for a POSIX shell.
std::string shell_quote(const std::string& s);

}  // namespace l2d::sweep
