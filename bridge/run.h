// The run library: one co-simulation from a RunSpec to a RunResult, the only place the sequence
// scenario -> one controller per AV -> engine -> loop -> sinks -> summary -> manifest -> outputs
// is assembled. `learn2drive run`, validate, ring-benchmark, the sweep's points and reproduce
// (through `run`), the tests and the loop benchmark all call run().
//
// The human-IDM AV: with a controller that has a human form (ControllerFactory::human_params, the
// `idm` controller), each AV drives with the human parameters of its road,
// and controller_config.params set on top of them win (av_controller_config). On a generated
// scenario (platoon, ring) they are the AV's VehicleSpec::idm (the --idm-params row of its id,
// else the file's '*' row, else the default human); on a generated SUMO road (freeway, ring2)
// the '*' row its humans' vType was built from (SumoRoad::human_idm), when one was given. Every
// other controller, the AVs of a SUMO road without a '*' row and those of a user's sumocfg get
// controller_config as it is.
//
// Outputs (when out_dir is set), written into a private staging folder beside out_dir and made
// visible together by one rename (common/staged_dir.h: all or nothing, out_dir locked for the run):
//   summary.csv          one row per vehicle that was in the network (bridge/summary.h), its figures
//                        over the metrics window [loop.metrics_from_s, end] (collisions: the whole run)
//   manifest.json        options, engine and version, true dt, seed, git commit, times, outcome,
//                        metrics_from_s, and av_controller_params: the parameters each AV's
//                        controller was built with ("v2: a_max_mps2=1 ... v0_mps=8"; "*: ..." for
//                        every AV of a SUMO road; "defaults" when there were none)
//   timeseries.csv       unless timeseries = false; a row per vehicle every timeseries_every_s
//   platoon_metrics.csv  with platoon_metrics (generated single-lane scenarios)
//   timespace.csv        with timespace_every_s > 0
//   network/             SUMO engines: the network and route files the run used (so FCD and
//                        emission outputs open in SUMO's tools); a user's sumocfg keeps its own
//   fcd.xml              SUMO's FCD output, with fcd
//   sumo/                every SUMO output file named by sumo_outputs (e.g. emission, tripinfo),
//                        and those a user's sumocfg names (SumoRoad::sumocfg_outputs: written
//                        here, sumo/<name>.xml as for sumo_outputs, not beside the sumocfg, where
//                        parallel runs would write the same file); sumo/warnings.log: SUMO's
//                        warnings and errors on a user's sumocfg (kept when there were any)
//   run.sumocfg          with save_sumocfg: a runnable SUMO configuration of this run's road
//   inputs.sum           with input_files: "l2d-run-inputs 1", then a line per input file as the run
//                        read it (at its start: one edited during the run is named in the
//                        manifest, inputs_changed_during_run, and on stderr),
//                        "fnv1a64 <16 hex digits> <size> <absolute path>" (common/checksum.h)
// Exit status of the run (RunResult::exit_code): 0, or kExitCollision (3) when vehicles collided
// (at any time, the warm-up before loop.metrics_from_s included).
// Errors are thrown (common/error.h) before anything is visible in out_dir. SIGINT, SIGTERM and
// SIGHUP end the run at its next tick with Interrupted (exit 128 + signal, common/signals.h):
// nothing new in out_dir, the staging and scratch folders removed. A caller that catches it may
// run again: the interrupt is cleared when the run's InterruptScope ends, unless the caller holds
// an InterruptScope of its own, in which every later run stops at once too.
#pragma once

#include "cosim.h"
#include "engine.h"
#include "manifest.h"
#include "metrics.h"
#include "platoon_metrics.h"
#include "scenario.h"
#include "summary.h"
#include "../common/output_path.h"
#include "../controller/registry.h"

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace l2d {

/// Sinks of an in-process caller, made once the table and the engine's true dt exist.
using SinkMaker = std::function<std::vector<MetricsSink*>(const VehicleTable& vehicles, double dt_s)>;

struct RunSpec {
    ScenarioSpec scenario;
    std::string controller;               ///< registry name of every AV's controller ("" = default_av_controller)
    ControllerConfig controller_config;
    std::string engine = "sumo";          ///< registry name
    EngineOptions engine_options;         ///< work_dir is made by run() when empty
    CoSimConfig loop;

    std::string out_dir;                  ///< "" = no files (in-process runs)
    /// Where the outputs will live when a caller moves out_dir afterwards (a sweep point's work
    /// folder becomes points/<id>): the "outputs:" line names it. "" = out_dir.
    std::string final_out_dir;
    bool timeseries = true;
    double timeseries_every_s = 0.0;      ///< 0 = every tick
    bool platoon_metrics = false;
    double timespace_every_s = 0.0;       ///< 0 = no timespace.csv
    bool fcd = false;                     ///< SUMO FCD output into out_dir/fcd.xml
    std::vector<std::string> sumo_outputs;  ///< SUMO output options (e.g. "emission-output"): files in out_dir/sumo/
    bool save_sumocfg = false;            ///< out_dir/run.sumocfg
    /// The run's input files (absolute paths): out_dir/inputs.sum records their checksums, so that
    /// a sweep notices an input edited after a point ran (tools/sweep/point_store.h).
    std::vector<std::string> input_files;
    std::string record_dir;               ///< the folder the outputs will be moved to (sweep points), for the manifest
    Manifest manifest;                    ///< options (as text) and fields of the command; run() adds its own
    SinkMaker extra_sinks;                ///< in-process sinks (tests, benchmarks)
    bool print = true;                    ///< progress and the summary table on stdout
};

struct RunResult {
    CoSimResult loop;
    std::vector<VehicleSummary> summary;
    std::optional<PlatoonMetrics> platoon;
    VehicleTable vehicles;
    double dt_s = 0.0;
    std::string engine_name, engine_version, outcome;
    int exit_code = 0;  ///< 0 or kExitCollision
    long long sumo_warnings = 0;  ///< lines "Warning: ..." in sumo/warnings.log (a user's sumocfg)
    /// --av-ids that did not enter the network before the end while other AVs did (comma-separated;
    /// also the manifest's av_ids_not_seen): the run is kept. With no AV at all it is refused.
    std::string av_ids_not_seen;
};

/// The ControllerConfig of one AV: `config` itself, except for a controller with a human form
/// (ControllerRegistry::human_params; the `idm` controller) and human parameters `human` (the AV's
/// VehicleSpec::idm, or its SUMO road's SumoRoad::human_idm; nullptr when it has none), where params
/// are that form's params for *human overridden by config.params
/// (the human-IDM AV above).
ControllerConfig av_controller_config(const std::string& controller, const ControllerConfig& config,
                                      const IdmParams* human);

/// The AV controller of a run that names none: the human-like AV of the scenario's engine road.
/// "idm" (the seed paper's IDM) on the generated single-lane scenarios, where nobody cuts in and
/// the benchmarks compare against it; "idm_sumo" (SUMO's IDM form, controller/idm_sumo.h) on a
/// SUMO road (--sumocfg, freeway, ring2), whose lane changes put faster vehicles close ahead,
/// for which the paper's form brakes to a standstill in one tick.
std::string default_av_controller(const ScenarioSpec& scenario);
/// Every name default_av_controller returns, for a caller that has no scenario yet (sweep: whether
/// a point without a controller option reads phi).
std::vector<std::string> default_av_controllers();

/// One step of length `dt_s` [s] as SUMO takes it [s]: its clock has 1 ms resolution, so 1/30 s
/// runs as 0.033 s (the run prints that), and a duration of 0.033 s is one step.
double one_step_s(double dt_s);

/// Whether `name` ("tripinfo-output", ...) is one of the SUMO outputs RunSpec::sumo_outputs may
/// switch on (written into out_dir/sumo/).
bool is_sumo_output(const std::string& name);

/// What `spec`'s run writes into out_dir (bridge/run.h's list above, as far as spec switches it
/// on): the files it replaces and the subfolders it replaces whole (network/, sumo/ on SUMO).
/// Throws InputError "<option>: <path> is inside --out's <entry>, which the run replaces ..." when
/// one of `inputs` (absolute or relative to the working folder) is one of them or lies below one
/// (a break-it review: --out s3 with the sumocfg in s3/network/ deleted the user's scenario at the
/// commit), except a road file the run copies back into network/ as it is (a rerun in place of
/// `run --sumocfg OUT/run.sumocfg --out OUT`). run() checks the scenario's own files; a command
/// checks its other inputs (--config, --model, ...) with it before the run.
void check_inputs_not_replaced(const RunSpec& spec, const std::vector<NamedPath>& inputs);

/// Runs `spec` to its end. Throws InputError / EngineError / OutputError (nothing written then);
/// loop.metrics_from_s must be finite, >= 0 and below the scenario's duration (when it has one).
RunResult run(RunSpec spec);

/// What run() checks before it touches a file or starts an engine (the spec's ranges, the
/// controller's name and every AV's parameters): throws the InputError run(spec) would, else
/// nothing. For commands that check all their runs before the first (tools/learn2drive/run_check.h).
void check_run(RunSpec spec);

/// Writes the SUMO sources of a generated scenario (nodes, edges, routes) to dir; returns their paths.
std::vector<std::string> write_scenario_sources(const ScenarioSpec& scenario, const std::string& dir);

}  // namespace l2d
