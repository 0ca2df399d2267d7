// l2d-train: trains the LSTM SVO controller (svo_trainer.h) on the OpenACC platoons and the
// CIRCLES I-24 freeway drives and writes the model file, its training report and the parity
// golden file. `l2d-train --help` lists every option with its default.
#include "common/error.h"
#include "tools/learn2drive/options_text.h"
#include "tools/train/svo_trainer.h"

#include <boost/program_options.hpp>

#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
namespace po = boost::program_options;

namespace {

/// Removes every "<dir>/" from text: paths under the working directory written relative to it.
void strip_dir(std::string& text, const std::string& dir) {
    for (std::size_t at; (at = text.find(dir + "/")) != std::string::npos;) text.erase(at, dir.size() + 1);
}

/// The command line as recorded in the model's meta: paths under the working directory (the
/// repository root, where the documented command runs) written relative to it, so that no path of
/// the machine that trained ends up in a shipped file.
std::string recorded_command(int argc, char** argv, const std::string& cwd) {
    std::string out = "l2d-train";
    for (int i = 1; i < argc; ++i) {
        std::string a = argv[i];
        strip_dir(a, cwd);
        out += " " + a;
    }
    return out;
}

void check_share(double v, const char* name) {
    if (!(v >= 0.0 && v <= 1.0)) throw po::error(std::string("--") + name + " must be in [0, 1]");
}

}  // namespace

// Long because: the option table (48 options, one line each) and their range checks, read top to
// bottom; a split would only move the list into a struct of the same fields.
int main(int argc, char** argv) {
    using namespace l2d::train;
    TrainOptions opt;
    TrainingDataSpec spec;
    std::string out, report_dir, golden, envelope = "comfort", seeds;
    bool quiet = false;
    po::options_description o(
        "l2d-train: trains the LSTM SVO controller (tools/train/svo_trainer.h). Default paths are relative to the "
        "working directory: run it from the repository root. Options");
    // clang-format off
    o.add_options()
        ("help", "print this help and exit")
        ("openacc", po::value(&spec.openacc_files)->multitoken(), "OpenACC platoon files (default: the four files of data/openacc-zalazone)")
        ("circles-split", po::value(&spec.circles_split_csv)->default_value("data/circles-i24-train/split.csv"), "CIRCLES I-24 split file (file,session,split); 'none' = no I-24 drives")
        ("human-idm", po::value(&spec.human_idm_path)->default_value("data/idm_params/circles_i24.csv"), "calibrated human IDM ('*' row): followers, labels, feature 9")
        ("follower-idm", po::value(&spec.follower_idm_path), "the rollout's followers only: IDM file, follower k (0-based) takes row v<k+3>, else driver d<k mod N + 1> of its d rows, else '*' (default: --human-idm's '*' row for all)")
        ("followers", po::value(&spec.followers)->default_value(5), "IDM followers in the closed-loop rollout (>= 2)")
        ("dt", l2d::cli::value_with_default(&spec.dt_s, spec.dt_s), "the model's step [s] (data resampled to it)")
        ("out", po::value(&out)->default_value("data/models/lstm_svo.l2dm"), "model file to write")
        ("report-dir", po::value(&report_dir), "report folder (default: the model's folder)")
        ("golden", po::value(&golden), "parity golden file (default: <report-dir>/<stem>_golden.txt)")
        ("envelope", po::value(&envelope)->default_value("comfort"), "comfort ([-3, 1.5 + 0.5 sin phi] m/s^2) or paper ([-0.6, 0.5 + 0.5 sin phi])")
        ("epochs", po::value(&opt.max_epochs)->default_value(opt.max_epochs), "maximum epochs")
        ("seed", po::value(&opt.seed)->default_value(opt.seed), "seed of every random draw")
        ("seeds", po::value(&seeds), "seed selection, comma separated (e.g. 20240605,20240607): one training per seed into <report-dir>/seeds/<seed>/, the one with the lowest validation-ring ratio at pi/2 among those whose validation rings need the safety filter on at most 1 % of ticks written as --out (svo_trainer.h choose_seed); each seed has the whole --max-minutes")
        ("piece-ticks", po::value(&opt.piece_ticks)->default_value(opt.piece_ticks), "ticks per piece = closed-loop horizon")
        ("piece-stride", po::value(&opt.train_piece_stride)->default_value(0), "training piece start-to-start ticks (0 = piece length)")
        ("val-stride", po::value(&opt.val_piece_stride)->default_value(0), "validation piece start-to-start ticks (0 = piece length)")
        ("max-pieces", po::value(&opt.max_train_pieces)->default_value(0), "pieces per split (0 = all; smoke tests)")
        ("seed-workers", po::value(&opt.seed_workers)->default_value(opt.seed_workers), "with --seeds: seeds trained at once, each in a forked process with --threads libtorch threads, logging to <report-dir>/seeds/<seed>/train.log (1 = one after another; the same results unless --max-minutes stops a seed, whose epochs may be slower side by side)")
        ("max-minutes", l2d::cli::value_with_default(&opt.max_minutes, opt.max_minutes), "wall-time limit [min]")
        ("threads", po::value(&opt.threads)->default_value(opt.threads), "libtorch threads")
        ("lr", po::value(&opt.lr)->default_value(opt.lr, "3e-3"), "AdamW learning rate")
        ("alpha", l2d::cli::value_with_default(&opt.alpha, opt.alpha), "weight of L_pred")
        ("beta", l2d::cli::value_with_default(&opt.beta, opt.beta), "weight of L_svo")
        ("gamma", l2d::cli::value_with_default(&opt.gamma, opt.gamma), "weight of L_smooth + L_trend")
        ("delta", l2d::cli::value_with_default(&opt.delta, opt.delta), "weight of L_gap")
        ("social-energy", l2d::cli::value_with_default(&opt.social_energy, opt.social_energy), "weight of the followers' energy next to U_coll")
        ("social-variance", l2d::cli::value_with_default(&opt.social_variance, opt.social_variance), "weight of the followers' speed variance over the piece next to U_coll (0 = off)")
        ("min-gap", l2d::cli::value_with_default(&opt.gap_band.min_gap_m, opt.gap_band.min_gap_m), "gap band: s_min = min-gap + min-time-gap v [m]")
        ("min-time-gap", l2d::cli::value_with_default(&opt.gap_band.min_time_gap_s, opt.gap_band.min_time_gap_s), "[s]")
        ("max-gap", l2d::cli::value_with_default(&opt.gap_band.max_gap_m, opt.gap_band.max_gap_m), "gap band: s_max = max-gap + max-time-gap v [m]")
        ("max-time-gap", l2d::cli::value_with_default(&opt.gap_band.max_time_gap_s, opt.gap_band.max_time_gap_s), "[s]")
        ("closing-decel", l2d::cli::value_with_default(&opt.closing_decel_mps2, opt.closing_decel_mps2), "L_gap: penalise states needing more braking than this to stop closing in [m/s^2] (0 = off)")
        ("lr-patience", po::value(&opt.lr_patience)->default_value(opt.lr_patience), "epochs without improvement before the lr halves")
        ("early-stop-patience", po::value(&opt.early_stop_patience)->default_value(opt.early_stop_patience), "epochs without improvement before stopping")
        ("select-max-lag", l2d::cli::value_with_default(&opt.select_max_lag, opt.select_max_lag), "model selection: prefer epochs lagging on at most this share of validation ticks (0 = off)")
        ("trend-margin", l2d::cli::value_with_default(&opt.trend_margin_self, opt.trend_margin_self), "L_trend margin on log U_self")
        ("trend-margin-social", l2d::cli::value_with_default(&opt.trend_margin_social, opt.trend_margin_social), "L_trend margin on log S")
        ("start-perturb", l2d::cli::value_with_default(&opt.start_perturb_share, opt.start_perturb_share), "share of training lanes starting off the human's state")
        ("cl-pred-share", l2d::cli::value_with_default(&opt.closed_loop_pred_share, opt.closed_loop_pred_share), "share of L_pred on the AV's own states")
        ("ring-weight", l2d::cli::value_with_default(&opt.ring_weight, opt.ring_weight), "weight of the ring lanes (the AV on a ring of wave-forming humans, svo_trainer.h; 0 = off)")
        ("ring-lanes", po::value(&opt.ring_lanes)->default_value(opt.ring_lanes), "ring rows per training round")
        ("ring-from-epoch", po::value(&opt.ring_from_epoch)->default_value(opt.ring_from_epoch), "first epoch that trains on the ring rows (earlier ones on the platoons alone)")
        ("ring-phase-restart", po::value(&opt.ring_phase_restart)->default_value(opt.ring_phase_restart), "1: the ring rows' first epoch restarts the lr schedule (lr back to --lr, plateau and early-stop counts to 0); 0: a plateau before it carries over")
        ("ring-min", l2d::cli::value_with_default(&opt.ring_min_m, opt.ring_min_m), "shortest training/validation ring [m]")
        ("ring-max", l2d::cli::value_with_default(&opt.ring_max_m, opt.ring_max_m), "longest training/validation ring [m]")
        ("ring-warm", l2d::cli::value_with_default(&opt.ring_warm_s, opt.ring_warm_s), "human-only warm-up of the rings before the AV takes over [s]")
        ("quiet", po::bool_switch(&quiet), "no per-epoch log");
    // clang-format on
    try {
        po::variables_map vm;
        po::store(po::parse_command_line(argc, argv, o), vm);
        if (vm.count("help")) {
            std::cout << o << "\n";
            return 0;
        }
        po::notify(vm);
        check_share(opt.start_perturb_share, "start-perturb");
        check_share(opt.closed_loop_pred_share, "cl-pred-share");
        check_share(opt.select_max_lag, "select-max-lag");
        if (spec.followers < 2 || spec.followers > 50) throw po::error("--followers must be in [2, 50]");
        if (opt.piece_ticks < 30 || opt.piece_ticks > 3000) throw po::error("--piece-ticks must be in [30, 3000]");
        if (!(spec.dt_s >= 0.01 && spec.dt_s <= 0.2)) throw po::error("--dt must be in [0.01, 0.2] s");
        if (opt.threads < 1 || opt.threads > 256) throw po::error("--threads must be in [1, 256]");
        if (!(opt.ring_weight >= 0.0 && opt.ring_weight <= 100.0)) throw po::error("--ring-weight must be in [0, 100]");
        if (opt.ring_lanes < 1 || opt.ring_lanes > 1024) throw po::error("--ring-lanes must be in [1, 1024]");
        if (opt.ring_from_epoch < 1) throw po::error("--ring-from-epoch must be >= 1");
        std::vector<unsigned long> seed_list;
        if (!seeds.empty()) {
            if (!vm["seed"].defaulted()) throw po::error("--seeds and --seed exclude each other");
            seed_list = l2d::cli::parse_list<unsigned long>(seeds, "seeds");
            check_seed_selection(opt, seed_list);
        }
        if (opt.seed_workers < 1 || opt.seed_workers > 64) throw po::error("--seed-workers must be in [1, 64]");
        if (opt.seed_workers > 1 && seed_list.empty()) throw po::error("--seed-workers needs --seeds");
        // The ring's mean gap L/22 - 5 m must exceed the humans' s0 = 2 m: L > 154 m.
        if (!(opt.ring_min_m > 160.0 && opt.ring_min_m <= opt.ring_max_m && opt.ring_max_m <= 2000.0))
            throw po::error("--ring-min and --ring-max must satisfy 160 < ring-min <= ring-max <= 2000 [m]");
        if (!(opt.ring_warm_s >= 0.0 && opt.ring_warm_s <= 3600.0)) throw po::error("--ring-warm must be in [0, 3600] s");
        if (envelope == "paper") opt.envelope = l2d::paper_envelope();
        else if (envelope != "comfort") throw po::error("--envelope must be comfort or paper");
        opt.verbose = !quiet;
        if (spec.circles_split_csv == "none") spec.circles_split_csv.clear();
        if (spec.openacc_files.empty())
            for (const char* f : {"handling_part22.csv", "handling_part26.csv", "handling_part35.csv", "handling_part40.csv"})
                spec.openacc_files.push_back(std::string("data/openacc-zalazone/") + f);
        if (report_dir.empty()) report_dir = fs::path(out).parent_path().string();
        if (report_dir.empty()) report_dir = ".";
        if (golden.empty()) golden = (fs::path(report_dir) / (fs::path(out).stem().string() + "_golden.txt")).string();
        PlatoonData data = load_training_data(spec);
        // Recorded sources relative to the working directory (no path of this machine in shipped files).
        const std::string cwd = fs::current_path().string();
        for (std::string* s : {&data.follower_source, &data.label_source, &data.describe}) strip_dir(*s, cwd);
        const std::string command = recorded_command(argc, argv, cwd);
        const TrainSummary s = seed_list.empty() ? train_svo(data, opt, out, report_dir, golden, command)
                                                 : train_svo_seeds(data, opt, seed_list, out, report_dir, golden, command);
        std::cout << "trained " << s.epochs_run << " epochs (best " << s.best_epoch << ") in " << s.seconds
                  << " s; model " << out << "\n";
    } catch (const po::error& e) {
        std::cerr << "l2d-train: " << e.what() << " (see --help)\n";
        return 2;
    } catch (const l2d::Error& e) {  // its own exit code: input 2, internal 1, interrupted 128 + signal
        std::cerr << "l2d-train: " << e.what() << "\n";
        return e.exit_code();
    } catch (const std::exception& e) {
        std::cerr << "l2d-train: " << e.what() << "\n";
        return 2;
    }
    return 0;
}
