// A user's SUMO configuration (.sumocfg), read for what the bridge must know before SUMO loads
// it: the files it names (each must be a readable file; paths are relative to the .sumocfg's
// folder, as SUMO takes them) and its time settings. It is read as XML (Boost.PropertyTree's
// parser, comments skipped, either quote style), the way SUMO reads it: every element with a
// `value` attribute, at any depth below <configuration>, sets the option of its name; SUMO's short
// and long synonyms count (n, net; r, routes; a, additional; b; e); a later element wins.
//   input: net-file, route-files, additional-files (comma-separated lists, as SUMO splits them;
//          blanks around a name are dropped, blanks inside it kept)
//   time:  begin, end, step-length [s] (seconds, or SUMO's h:m:s and d:h:m:s clock forms);
//          end -1 is SUMO's "no end"; step-length within [kMinStepLength_s, kMaxStepLength_s]
//   random_number: seed (an integer in [0, 2147483647]; `run` uses it when --seed is not given)
//   outputs: every option named *-output or *-dump with a value, and SUMO's other output options
//          (sumo_output_file; run redirects them, bridge/run.h); save-state.files is refused (its
//          files are the user's names per save time: save-state.times alone writes OUT/sumo/state_TIME)
//   mesosim: refused when true (the bridge drives vehicles on lanes; SUMO's mesoscopic model has
//          none, and its TraCI speed and lane-change commands do not apply)
// write_sumocfg() writes a runnable .sumocfg (the inverse, for --save-sumocfg).
#pragma once

#include "../controller/checks.h"  // kMinStepLength_s, kMaxStepLength_s

#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace l2d {

struct SumoConfig {
    std::string path;                           ///< the .sumocfg as given
    std::string net_file;                       ///< absolute
    std::vector<std::string> route_files;       ///< absolute
    std::vector<std::string> additional_files;  ///< absolute
    /// The other input files it names (is_other_input_option: weight-files, load-state, ...),
    /// absolute, as SUMO reads them (not copied into OUT/network/; summed in inputs.sum).
    std::vector<std::string> other_input_files;
    std::optional<double> begin_s, step_length_s;
    std::optional<double> end_s;                ///< absent when not given or -1 (SUMO: no end)
    std::optional<unsigned long long> seed;     ///< random_number: seed (SUMO's default 23423 when absent)
    /// Output options the configuration sets (sumo_output_file names a file for them, e.g.
    /// tripinfo-output): `run` writes them into its own output folder instead (bridge/run.h).
    std::vector<std::string> outputs;
    /// Options the configuration sets that the run replaces (the SUMO engine's collision.action
    /// warn and collision.mingap-factor 0, bridge/sumo_engine.h; output-prefix "", so that the
    /// outputs and SUMO's warnings are in OUT/sumo/ by their own names), as (name, value) where the
    /// value differs: `run` says so on stderr.
    std::vector<std::pair<std::string, std::string>> replaced;
};

/// SUMO options (without dashes) that name input files besides net-file, route-files and
/// additional-files: weight-files (-w, weights), load-state, edgedata-files (data-files),
/// gui-settings-file (-g), astar.all-distances, astar.landmark-distances,
/// device.ssm.filter-edges.input-file. A sweep that resumed after a change of a
/// weight file kept the point's old result (a break-it review): they are a run's inputs too.
bool is_other_input_option(const std::string& name);

/// The file name under OUT/sumo/ that `run` writes a SUMO output option into (bridge/run.h), or ""
/// when `name` (without dashes) is no output option: every name ending in -output or -dump gets
/// its first word ("tripinfo-output" -> "tripinfo.xml", as for --sumo-output), and the outputs
/// named otherwise get theirs: device.ssm.file -> ssm.xml, device.rerouting.output ->
/// rerouting.xml, device.toc.file -> toc.xml, device.taxi.dispatch-algorithm.output ->
/// taxi-dispatch.xml, device.taxi.idle-algorithm.output -> taxi-idle.xml, save-state.prefix ->
/// "state" (a prefix: SUMO adds _TIME.xml.gz). A break-it review saw the latter written beside the
/// .sumocfg or wherever --sumo-arg named them, by every point of a sweep into the same file.
std::string sumo_output_file(const std::string& name);

/// A SUMO option a run refuses wherever it is set, in a .sumocfg or by `run --sumo-arg` (one list
/// for both): SUMO would write or print something and run no simulation (save-configuration,
/// save-template, save-schema, help, version), print every option's value on the run's terminal
/// (print-options), bring vehicles the bridge does not track (load-state: AVs drove into them and
/// no output had them, a break-it review), drive without lanes (mesosim) or wait for a TraCI
/// client that never comes (remote-port: the run hung without a word, and an interrupt then
/// segfaulted in SUMO, leaving the staging folder; a break-it review).
struct RefusedSumoOption {
    enum class Set { when_true, when_named, when_not_zero };
    const char* name;     ///< without dashes
    const char* synonym;  ///< SUMO's one-letter synonym without its dash, or ""
    Set set;              ///< a switch is set when true, a file option when it names one, a port when not 0
    const char* reason;   ///< "SUMO would ... (what to do instead)"
};

/// The entry for `name` (long or one-letter synonym, without dashes), or nullptr.
const RefusedSumoOption* refused_sumo_option(const std::string& name);

/// SUMO's file lists: comma-separated, blanks around each name dropped.
std::vector<std::string> split_sumo_list(const std::string& value);

/// The hrefs of SUMO's <include href="..."/> elements in an XML text, as written.
std::vector<std::string> include_hrefs(const std::string& text);

/// Every file `file` (a route or additional file, plain or gzipped) brings in through <include>,
/// and what those include (at most 8 levels deep): absolute, each once, regular files only (an
/// href that names none is SUMO's to report). A sweep point resumed after a change of a vType file
/// that its route file included kept its old result (a break-it review: mean speed 25.6 m/s where a
/// fresh sweep gave 14.3).
std::vector<std::string> included_files(const std::string& file);

/// What the route and additional files `files` declare of their vTypes (declared_vtypes).
struct DeclaredVTypes {
    /// The ids starting with the prefix asked for, of <vType> and <vTypeDistribution> elements.
    std::set<std::string> prefixed_ids;
    /// vType id -> (its car-following model, the file declaring it), for the vTypes that name one:
    /// carFollowModel="NAME", or a <carFollowing-NAME> element inside the vType. The others drive
    /// SUMO's carfollow.model option (Krauss by default).
    std::map<std::string, std::pair<std::string, std::string>> car_follow_models;
    /// vType id -> (its laneChangeModel attribute, the file declaring it), for the vTypes that
    /// name one (SL2015 needs SUMO's sublane model: sumo_engine refuses it without one).
    std::map<std::string, std::pair<std::string, std::string>> lane_change_models;
};

/// The vTypes declared in `files` (route and additional files, plain or gzipped; streamed line by
/// line, as a route file can be hundreds of MB, a tag spread over several lines joined; a file
/// that cannot be read is skipped: SUMO reports it): the ids starting with `prefix`, for the AVs'
/// vType copies (av_<type>), which must not take a name the user's files declare later, and the
/// car-following models (an AV of an EIDM vType is refused, sumo_engine). Throws
/// InputError "FILE: vType 'ID': ATTR is not a number ..." for a vType attribute that is NaN
/// (a break-it review: accel="nan" made SUMO assert in MSCFModel and abort, exit 134, the run's
/// staging folder left behind), and "FILE: vType 'ID': emergencyDecel E m/s^2 is below decel D
/// m/s^2 ..." for the same abort (decel as given, else SUMO's 4.5 when the vType names no vClass).
DeclaredVTypes declared_vtypes(const std::vector<std::string>& files, const std::string& prefix);

/// Reads and checks `path` (a regular file of at most 16 MiB, well-formed XML with a
/// <configuration> root, a net-file, every named file present, the numbers and the step length as
/// above, end after begin, no mesosim). Throws InputError("--sumocfg PATH: <problem>").
SumoConfig read_sumocfg(const std::string& path);

/// Writes a .sumocfg naming the given files (absolute paths), begin/end [s], step length [s]
/// and the extra options as `name value` pairs (without leading dashes). Atomic.
void write_sumocfg(const std::string& path, const std::string& net_file, const std::vector<std::string>& route_files,
                   const std::vector<std::string>& additional_files, double begin_s, double end_s, double step_length_s,
                   const std::vector<std::pair<std::string, std::string>>& extra);

/// The outputs an additional file declares (detectors, meanData, probes: `file` of e1Detector /
/// inductionLoop, e2Detector / laneAreaDetector, e3Detector / entryExitDetector,
/// instantInductionLoop, edgeData, laneData, edgeRelations, tazRelations, routeProbe, vTypeProbe;
/// `output` of calibrator; `dest` of timedEvent (SaveTLSStates and the like); the `value` of a
/// <param key="file"> (an actuated traffic light's detector output), which a break-it review saw
/// written into the run's scratch folder and deleted with it), redirected into `output_dir` (a break-it review: they were written
/// beside the sumocfg, outside --out, and a sweep's points all wrote one edgedata.xml into invalid
/// XML). When the file declares any, a copy with each such path replaced by
/// output_dir/<its file name> (one name per distinct file: "e1.xml", "e1-2.xml", ...; `names`
/// carries them over the run's files) and every other relative `file` / `href` made absolute (to
/// the original's folder, as SUMO resolves them) is written to `copy_path` and that is returned;
/// otherwise `path` itself. A file it <include>s that declares outputs gets a copy of its own
/// (`copy_path`-includeN.xml), which the includer's copy names. Throws InputError naming the file
/// when it is not well-formed XML.
using OutputNames = std::map<std::string, std::string>;  ///< an output's original path -> its file name
std::string redirect_additional_outputs(const std::string& path, const std::string& output_dir,
                                        const std::string& copy_path, OutputNames& names);

/// For a kept copy of an additional file (--save-sumocfg's OUT/network/): rewrites in place each
/// output it declares (as above) to a bare file name, so that SUMO run on OUT/run.sumocfg writes
/// it beside the copy. A break-it review's detector file "../out/e1.xml", copied unchanged, made
/// `sumo -c run.sumocfg` fail ("Could not build output file"), and an absolute path would have
/// written into the user's folder. Names stay distinct across the kept files (`names`); includes
/// are left as they are (they are kept files of their own). Throws InputError when not XML.
void localise_kept_outputs(const std::string& path, OutputNames& names);

/// Files as SUMO lists them in one option (comma-separated).
std::string sumo_file_list(const std::vector<std::string>& files);

}  // namespace l2d
