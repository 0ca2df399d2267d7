#include "tools/sweep/job_scripts.h"

namespace l2d::sweep {

std::string shell_quote(const std::string& s) {
    std::string out = "'";
    for (char c : s) {
        if (c == '\'')
            out += "'\\''";
        else
            out += c;
    }
    return out + "'";
}

namespace {
std::string point_command(const JobScriptSpec& spec, const std::string& index) {
    return shell_quote(spec.learn2drive) + " sweep --grid " + shell_quote(spec.grid) + " --out " +
           shell_quote(spec.out_dir) + " --point " + index;
}
std::string merge_command(const JobScriptSpec& spec) {
    return shell_quote(spec.learn2drive) + " sweep --grid " + shell_quote(spec.grid) + " --out " +
           shell_quote(spec.out_dir) + " --merge";
}
}  // namespace

std::string slurm_script(const JobScriptSpec& spec) {
    const std::string last = std::to_string(spec.points == 0 ? 0 : spec.points - 1);
    return "#!/bin/bash\n"
           "# Slurm job array of a learn2drive sweep: one task per grid point (" +
           std::to_string(spec.points) +
           " points).\n"
           "#   submit: sbatch " + shell_quote(spec.out_dir + "/sweep.slurm") +
           "\n"
           "#   then:   " + merge_command(spec) +
           "\n"
           "#SBATCH --job-name=l2d-sweep\n"
           "#SBATCH --array=0-" + last +
           "\n"
           "#SBATCH --ntasks=1\n"
           "#SBATCH --cpus-per-task=1\n"
           "#SBATCH --output=" + spec.out_dir + "/slurm/%A_%a.out\n"
           "set -euo pipefail\n"
           "cd " + shell_quote(spec.work_dir) + "\n"
           "exec " + point_command(spec, "\"$SLURM_ARRAY_TASK_ID\"") + "\n";
}

std::string parallel_script(const JobScriptSpec& spec) {
    const std::string jobs = spec.parallel_jobs > 0 ? " -j " + std::to_string(spec.parallel_jobs) : "";
    return "#!/bin/sh\n"
           "# GNU parallel run of a learn2drive sweep: one job per grid point (" +
           std::to_string(spec.points) +
           " points), then the merge.\n"
           "# Finished points are skipped, so the script can be rerun after an interruption.\n"
           "set -eu\n"
           "cd " + shell_quote(spec.work_dir) + "\n"
           "status=0\n"
           "seq 0 " + std::to_string(spec.points == 0 ? 0 : spec.points - 1) + " | parallel" + jobs +
           " --halt never " + point_command(spec, "{}") + " || status=$?\n" + merge_command(spec) +
           "\n"
           "exit $status\n";
}

}  // namespace l2d::sweep
