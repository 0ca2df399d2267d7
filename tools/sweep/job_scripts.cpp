#include "tools/sweep/job_scripts.h"

#include "common/error.h"
#include "common/atomic_file.h"
#include "common/format.h"
#include "common/process.h"
#include "common/signals.h"

#include <algorithm>
#include <regex>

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
/// `text` inside a Slurm file-name pattern (#SBATCH --output): a '%' is written "%%", Slurm's
/// literal percent sign (a break-it review: a --out with "100%x" became the job's name there).
std::string slurm_pattern_text(const std::string& text) {
    std::string out;
    for (char c : text) out += c == '%' ? std::string("%%") : std::string(1, c);
    return out;
}
std::string merge_command(const JobScriptSpec& spec) {
    return shell_quote(spec.learn2drive) + " sweep --grid " + shell_quote(spec.grid) + " --out " +
           shell_quote(spec.out_dir) + " --merge";
}

/// Whether bash parses `text` (`bash -n -c TEXT`, nothing run); true when there is no bash here.
/// "" when `text` parses in bash (or there is no bash: the check is skipped), else bash's first
/// complaint without its "<bash>: -c: " prefix (the message named no reason; noticed with the check).
std::string bash_refusal(const std::string& text) {
    static const std::string bash = find_program("bash");
    if (bash.empty()) return "";
    const TempPath work(make_temp_dir(temp_folder(), "l2d-bash-n-"));
    const std::string log = (work.path() / "bash.log").string();
    // With extglob on: bash -n runs no `shopt -s extglob` line, so @(a|b) after one was refused
    // (a review of the check); the other parse-changing options are rare in a job's set-up.
    if (run_process(ProcessSpec({bash, "-O", "extglob", "-n", "-c", text}, log)) == 0) return "";
    std::string said = try_read_whole_file(log).value_or("");
    said = trimmed(said.substr(0, said.find('\n')));
    for (const std::string& prefix : {bash + ": -c: ", bash + ": ", std::string("bash: -c: "), std::string("bash: ")})
        if (said.rfind(prefix, 0) == 0) said.erase(0, prefix.size());
    return said.empty() ? "it does not parse" : printable_message(said);
}

/// The set-up lines, as the scripts run them one after the other, parse in bash (a break-it review:
/// --slurm-setup 'echo "unterminated' was written into scripts that `bash -n` refuses, so every
/// task failed on the nodes). InputError naming the first line that does not parse alone (lines
/// that parse only together, an `if` over several, are accepted).
void check_setup_syntax(const std::vector<std::string>& setup) {
    std::string all;
    for (const auto& line : setup) all += line + "\n";
    if (setup.empty()) return;
    std::string why = bash_refusal(all);
    if (why.empty()) return;
    std::string bad = setup.front();
    for (const auto& line : setup)
        if (const std::string alone = bash_refusal(line); !alone.empty()) {
            bad = line;
            why = alone;
            break;
        }
    throw InputError("--slurm-setup: '" + bad + "' is not valid shell (bash -n refuses " +
                     (setup.size() > 1 ? "the set-up lines" : "it") + ": " + why + "): the job scripts would not run");
}

}  // namespace

void validate(const SlurmOptions& o) {
    // Slurm's --time formats: minutes, MM:SS, HH:MM:SS, D-HH, D-HH:MM, D-HH:MM:SS.
    static const std::regex time_re(R"(\d+(:\d{1,2}){0,2}|\d+-\d{1,2}(:\d{1,2}){0,2})");
    static const std::regex mem_re(R"(\d+[KMGT]?)");
    static const std::regex name_re(R"([A-Za-z0-9_.,+-]+)");
    if (!o.time.empty() && !std::regex_match(o.time, time_re))
        throw InputError("--slurm-time: '" + o.time + "' is not a Slurm time (MM, MM:SS, HH:MM:SS, D-HH, D-HH:MM, D-HH:MM:SS)");
    if (!o.mem.empty() && !std::regex_match(o.mem, mem_re))
        throw InputError("--slurm-mem: '" + o.mem + "' is not a Slurm memory size (a whole number, optional K, M, G or T, e.g. 2G)");
    if (!o.partition.empty() && !std::regex_match(o.partition, name_re))
        throw InputError("--slurm-partition: '" + o.partition + "' is not a partition name (letters, digits, _ . , + -)");
    if (!o.account.empty() && !std::regex_match(o.account, name_re))
        throw InputError("--slurm-account: '" + o.account + "' is not an account name (letters, digits, _ . , + -)");
    for (const auto& line : o.setup)
        if (line.find_first_of("\n\r") != std::string::npos || line.empty())
            throw InputError("--slurm-setup: each set-up line must be one non-empty line (repeat the option for more)");
    check_setup_syntax(o.setup);
    if (o.max_array < 1) throw InputError("--slurm-max-array: must be >= 1");
    if (o.throttle < 0) throw InputError("--slurm-throttle: must be >= 0 (0 = no limit)");
}

std::vector<std::pair<std::size_t, std::size_t>> slurm_chunks(std::size_t points, std::size_t max_array) {
    std::vector<std::pair<std::size_t, std::size_t>> out;
    for (std::size_t offset = 0; offset < points; offset += max_array)
        out.emplace_back(offset, std::min(max_array, points - offset));
    return out;
}

namespace {

std::string array_range(std::size_t size, int throttle) {
    return "0-" + std::to_string(size == 0 ? 0 : size - 1) + (throttle > 0 ? "%" + std::to_string(throttle) : "");
}

/// The #SBATCH lines both batch scripts share, then the set-up lines and strict mode. Set-up lines
/// run before `set -u`: module systems' shell functions often read unset variables.
std::string slurm_common(const SlurmOptions& o) {
    std::string h = "#SBATCH --ntasks=1\n#SBATCH --cpus-per-task=1\n";
    if (!o.time.empty()) h += "#SBATCH --time=" + o.time + "\n";
    if (!o.mem.empty()) h += "#SBATCH --mem=" + o.mem + "\n";
    if (!o.partition.empty()) h += "#SBATCH --partition=" + o.partition + "\n";
    if (!o.account.empty()) h += "#SBATCH --account=" + o.account + "\n";
    return h;
}

std::string slurm_body_start(const SlurmOptions& o, const JobScriptSpec& spec) {
    std::string b = "set -e\n";
    if (!o.setup.empty()) b += "# set-up (--slurm-setup)\n";
    for (const auto& line : o.setup) b += line + "\n";
    return b + "set -euo pipefail\ncd " + shell_quote(spec.work_dir) + "\n";
}

/// sweep-submit.sh (job_scripts.h) for the chunks of `spec`, the array script `array_file` and the
/// merge script `merge_file`.
std::string submit_script(const JobScriptSpec& spec, const SlurmOptions& o,
                          const std::vector<std::pair<std::size_t, std::size_t>>& chunks, const std::string& array_file,
                          const std::string& merge_file) {
    const std::string n = std::to_string(spec.points), nchunks = std::to_string(chunks.size());
    const std::string throttle = o.throttle > 0 ? "%" + std::to_string(o.throttle) : "";
    std::string submit =
        "#!/bin/sh\n"
        "# Submits the " + n + " points of a learn2drive sweep as " + nchunks + " Slurm job array(s) of at most " +
        std::to_string(o.max_array) + " tasks\n"
        "# (every array index stays below Slurm's MaxArraySize), then the merge as a job that starts when all\n"
        "# of them have ended." +
        (o.throttle > 0 ? " Throttle " + throttle + ": each array also waits for the one before, so at most " +
                              std::to_string(o.throttle) + "\n# tasks run at once over the whole sweep."
                        : "") +
        "\n# Arguments go to every sbatch call (e.g. --qos=NAME), but --wait (-W): it goes to the merge's\n"
        "# alone, so every array is submitted at once and the script returns when the merge has ended.\n"
        "set -eu\n"
        "wait=\"\"\n"
        "for arg do\n"
        "    shift\n"
        "    case $arg in\n"
        "        --wait|-W) wait=--wait ;;\n"
        "        *) set -- \"$@\" \"$arg\" ;;\n"
        "    esac\n"
        "done\n"
        "# An interrupt between two sbatch calls would leave arrays unsubmitted: ignored until the\n"
        "# merge is submitted (an interrupt while --wait waits for the merge stops the script as usual).\n"
        "trap '' INT TERM HUP\n"
        "status=0\n"
        "ids=\"\"\n"
        "j=\"\"\n"
        "submitted() {  # JOB_TEXT FIRST LAST: records sbatch's job id\n"
        "    j=${1%%;*}\n"
        "    if [ -z \"$j\" ]; then echo \"sweep-submit: sbatch failed for points $2..$3\" >&2; exit 1; fi\n"
        "    ids=\"$ids:$j\"\n"
        "    echo \"points $2..$3: job array $j\"\n"
        "}\n";
    for (std::size_t k = 0; k < chunks.size(); ++k) {
        const auto [offset, size] = chunks[k];
        const std::string dep = (o.throttle > 0 && k > 0) ? " --dependency=afterany:\"$j\"" : "";
        submit += "out=$(sbatch --parsable \"$@\"" + dep + " --array=" + array_range(size, o.throttle) + " " +
                  shell_quote(array_file) + " " + std::to_string(offset) + ") || status=$?\n"
                  "submitted \"$out\" " + std::to_string(offset) + " " + std::to_string(offset + size - 1) + "\n";
    }
    submit += "if [ -n \"$wait\" ]; then\n"
              "    trap - INT TERM HUP\n"
              "    echo \"merge into \"" + shell_quote(spec.out_dir + "/results.csv") + "\": waiting for it to end\"\n"
              "fi\n"
              "out=$(sbatch --parsable $wait \"$@\" --dependency=afterany$ids " + shell_quote(merge_file) +
              ") || status=$?\n"
              "echo \"merge into \"" + shell_quote(spec.out_dir + "/results.csv") + "\": job ${out%%;*}\"\n"
              "exit $status\n";
    return submit;
}

}  // namespace

SlurmScripts slurm_scripts(const JobScriptSpec& spec, const SlurmOptions& o) {
    validate(o);
    // #SBATCH lines take a double-quoted value (a folder with spaces); a '"' or a line break
    // cannot be written into one, and a '\' in --output turns off sbatch's %A and %a there
    // (sbatch(1): every task would write one log; a break-it review, checked against the manual).
    if (spec.out_dir.find_first_of("\"\n\r\\") != std::string::npos)
        throw InputError("--out: " + spec.out_dir + ": a folder whose path holds '\"', '\\' or a line break cannot be "
                         "written into the #SBATCH lines of --emit slurm");
    const auto chunks = slurm_chunks(spec.points, o.max_array);
    const std::size_t first = chunks.empty() ? 0 : chunks.front().second;
    const std::string n = std::to_string(spec.points), nchunks = std::to_string(chunks.size());
    const std::string array_file = spec.out_dir + "/sweep.slurm", merge_file = spec.out_dir + "/sweep-merge.slurm",
                      submit_file = spec.out_dir + "/sweep-submit.sh";
    SlurmScripts s;
    s.array = "#!/bin/bash\n"
              "# Slurm job array of a learn2drive sweep: task i runs grid point OFFSET + i (OFFSET = the first\n"
              "# argument, default 0). " + n + " points in " + nchunks + " array(s) of at most " +
              std::to_string(o.max_array) + " tasks.\n"
              "#   submit every chunk, then the merge: sh " + shell_quote(submit_file) + "\n"
              "#   one chunk by hand:                  sbatch --array=0-(SIZE-1) " + shell_quote(array_file) + " OFFSET\n"
              "#SBATCH --job-name=l2d-sweep\n"
              "#SBATCH --array=" + array_range(first, o.throttle) + "\n" + slurm_common(o) +
              "#SBATCH --output=\"" + slurm_pattern_text(spec.out_dir) + "/slurm/%A_%a.out\"\n" + slurm_body_start(o, spec) +
              "offset=${1:-0}\n"
              "exec " + point_command(spec, "\"$((offset + SLURM_ARRAY_TASK_ID))\"") + "\n";
    s.merge = "#!/bin/bash\n"
              "# Merges the finished points of a learn2drive sweep into " + spec.out_dir + "/results.csv\n"
              "# (exit 1 when points are missing); sweep-submit.sh runs it after every array.\n"
              "#SBATCH --job-name=l2d-sweep-merge\n" + slurm_common(o) +
              "#SBATCH --output=\"" + slurm_pattern_text(spec.out_dir) + "/slurm/merge-%j.out\"\n" + slurm_body_start(o, spec) +
              "exec " + merge_command(spec) + "\n";
    s.submit = submit_script(spec, o, chunks, array_file, merge_file);
    return s;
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
           // One argument: parallel hands its command to a shell, so a command given as several
           // words would lose their quoting (a --out with a space broke every point).
           " --halt never " + shell_quote(point_command(spec, "{}")) + " || status=$?\n" + merge_command(spec) +
           "\n"
           "exit $status\n";
}

}  // namespace l2d::sweep
