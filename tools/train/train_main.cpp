// l2d-train: trains the LSTM SVO controller on OpenACC platoon data (see svo_trainer.h) and writes
// the model file, its training report and the parity golden file.
//   l2d-train [--data FILE ...] [--idm-params FILE] [--out data/models/lstm_svo.l2dm]
//             [--report-dir DIR] [--golden FILE] [--epochs N] [--seed S] [--max-pieces N]
//             [--tail-ticks N] [--max-minutes M] [--threads N] [--lr X] [--alpha A] [--beta B]
//             [--gamma G] [--lr-patience N] [--early-stop-patience N] [--piece-stride TICKS] [--val-stride TICKS]
//             [--trend-margin M] [--trend-margin-coll M] [--open-loop] [--start-perturb SHARE] [--cl-pred-share S] [--quiet]
// Defaults: the four ZalaZONE files of data/openacc-zalazone, data/idm_params/*.csv if present
// (first in name order), 3 followers, dt 1/30 s, report and golden next to the model.
#include "tools/train/svo_trainer.h"

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

int main(int argc, char** argv) {
    using namespace l2d::train;
    const std::string src = L2D_SOURCE_DIR;
    std::vector<std::string> files;
    std::string idm_params, out = src + "/data/models/lstm_svo.l2dm", report_dir, golden;
    bool golden_set = false;
    TrainOptions opt;
    std::string command = "l2d-train";
    try {
        for (int i = 1; i < argc; ++i) {
            const std::string a = argv[i];
            command += " " + a;
            const auto value = [&]() -> std::string {
                if (i + 1 >= argc) throw std::runtime_error(a + " needs a value");
                command += std::string(" ") + argv[i + 1];
                return argv[++i];
            };
            if (a == "--data") files.push_back(value());
            else if (a == "--idm-params") idm_params = value();
            else if (a == "--out") out = value();
            else if (a == "--report-dir") report_dir = value();
            else if (a == "--golden") golden = value(), golden_set = true;
            else if (a == "--epochs") opt.max_epochs = std::stoi(value());
            else if (a == "--seed") opt.seed = std::stoul(value());
            else if (a == "--max-pieces") opt.max_train_pieces = std::stoul(value());
            else if (a == "--tail-ticks") opt.tail_ticks = std::stoi(value());
            else if (a == "--max-minutes") opt.max_minutes = std::stod(value());
            else if (a == "--threads") opt.threads = std::stoi(value());
            else if (a == "--lr") opt.lr = std::stod(value());
            else if (a == "--alpha") opt.alpha = std::stod(value());
            else if (a == "--beta") opt.beta = std::stod(value());
            else if (a == "--gamma") opt.gamma = std::stod(value());
            else if (a == "--lr-patience") opt.lr_patience = std::stoi(value());
            else if (a == "--early-stop-patience") opt.early_stop_patience = std::stoi(value());
            else if (a == "--piece-stride") opt.train_piece_stride = std::stoi(value());
            else if (a == "--val-stride") opt.val_piece_stride = std::stoi(value());
            else if (a == "--trend-margin") opt.trend_margin_self = std::stod(value());
            else if (a == "--trend-margin-coll") opt.trend_margin_coll = std::stod(value());
            else if (a == "--quiet") opt.verbose = false;
            else if (a == "--open-loop") opt.closed_loop = false;
            else if (a == "--start-perturb") opt.start_perturb_share = std::stod(value());
            else if (a == "--cl-pred-share") opt.closed_loop_pred_share = std::stod(value());
            else throw std::runtime_error("unknown option " + a);
        }
        for (const auto& [name, share] : {std::pair{"--start-perturb", opt.start_perturb_share},
                                          std::pair{"--cl-pred-share", opt.closed_loop_pred_share}})
            if (!(share >= 0.0 && share <= 1.0)) throw std::runtime_error(std::string(name) + " must be in [0, 1]");
        if (files.empty())
            for (const char* f : {"handling_part22.csv", "handling_part26.csv", "handling_part35.csv",
                                  "handling_part40.csv"})
                files.push_back(src + "/data/openacc-zalazone/" + f);
        if (idm_params.empty() && fs::is_directory(src + "/data/idm_params")) {
            std::vector<std::string> found;
            for (const auto& e : fs::directory_iterator(src + "/data/idm_params"))
                if (e.path().extension() == ".csv") found.push_back(e.path().string());
            std::sort(found.begin(), found.end());
            if (!found.empty()) idm_params = found.front();
        }
        if (report_dir.empty()) report_dir = fs::path(out).parent_path().string();
        if (report_dir.empty()) report_dir = ".";
        if (!golden_set) golden = (fs::path(report_dir) / (fs::path(out).stem().string() + "_golden.txt")).string();
        const PlatoonData data = load_platoon_data(files, 1.0 / 30.0, 3, idm_params);
        const TrainSummary s = train_svo(data, opt, out, report_dir, golden, command);
        std::cout << "trained " << s.epochs_run << " epochs (best " << s.best_epoch << ") in " << s.seconds
                  << " s; model " << out << "\n";
    } catch (const std::exception& e) {
        std::cerr << "l2d-train: " << e.what() << "\n";
        return 2;
    }
    return 0;
}
