// Training tool (libtorch): the L_svo gradient reaches the network through the IDM follower
// rollout, and a tiny 2-epoch training lowers the loss and writes a model the Eigen side loads.
#include "controller/lstm_model.h"
#include "tools/train/svo_trainer.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace l2d::train {
namespace {

TEST(SvoRollout, CollectiveUtilityGradientReachesTheNetwork) {
    torch::manual_seed(3);
    SvoNet net(0.0);
    const std::int64_t B = 4, F = 3;
    auto h = torch::zeros({1, B, kLstmHidden});
    auto c = torch::zeros({1, B, kLstmHidden});
    const auto phi = torch::full({B}, 1.0f);
    const auto a = envelope_accel(net->forward(torch::randn({B, kSeqLen, kLstmInputs}), h, c), phi, LstmEnvelope{});
    const FollowerIdmTensors idm{std::vector<IdmParams>(static_cast<std::size_t>(F))};
    const auto ro = svo_rollout(a, torch::full({B}, 10.0f), torch::full({B, F}, 10.0f), torch::full({B, F}, 15.0f),
                                idm, 1.0 / 30.0, 75);
    ro.u_coll.sum().backward();  // U_coll only: the gradient can come only through the followers
    const auto g = net->lstm->named_parameters()["weight_ih_l0"].grad();
    ASSERT_TRUE(g.defined());
    EXPECT_GT(g.abs().sum().item<double>(), 0.0);
    EXPECT_GT(net->out->weight.grad().abs().sum().item<double>(), 0.0);
}

TEST(SvoTraining, TwoEpochSmokeRunLowersTheLossAndWritesALoadableModel) {
    const std::string src = L2D_SOURCE_DIR;
    const PlatoonData data =
        load_platoon_data({src + "/data/openacc-zalazone/handling_part22.csv"}, 1.0 / 30.0, 3, "");
    TrainOptions opt;
    opt.max_epochs = 2;
    opt.max_train_pieces = 8;
    opt.piece_windows = 4;
    opt.verbose = false;
    const auto dir = std::filesystem::temp_directory_path() / "l2d_train_smoke";
    std::filesystem::create_directories(dir);
    const std::string model = (dir / "smoke.l2dm").string();
    const TrainSummary s = train_svo(data, opt, model, dir.string(), (dir / "smoke_golden.txt").string(), "test");
    EXPECT_EQ(s.epochs_run, 2);
    EXPECT_LT(s.final_objective, s.initial_objective);
    EXPECT_NO_THROW(LstmNetwork::load(model));
    EXPECT_TRUE(std::filesystem::exists(dir / "smoke_report.md"));
    EXPECT_TRUE(std::filesystem::exists(dir / "smoke_epochs.csv"));
}

}  // namespace
}  // namespace l2d::train
