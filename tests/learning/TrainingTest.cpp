// Training end to end on a small generated BEV folder: the held-out pixels separate (AUROC of the cosine
// similarity to the traversable mean >= 0.9), checkpoints resume, the config file reads.
#include "trav/learning/BevDataset.h"
#include "trav/learning/Trainer.h"
#include "trav/learning/TrainingConfig.h"
#include "trav/learning/TraversabilityModel.h"

#include "SyntheticBevData.h"
#include "TrainingSteps.h"
#include "ValidationScore.h"

#include "trav/core/Error.h"

#include <ATen/ATen.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <sstream>

namespace trav::learning
{
    namespace
    {
        namespace fs = std::filesystem;
        constexpr int kSize = 48;

        double auroc(const std::vector<double> &positives, const std::vector<double> &negatives)
        {
            return rankAuroc(std::vector<float>(positives.begin(), positives.end()),
                             std::vector<float>(negatives.begin(), negatives.end()));
        }

        TrainingConfig tinyTraining()
        {
            TrainingConfig c;
            c.network.base_width = 8;
            c.network.feature_dim = 16;
            c.network.bev_rows = kSize;
            c.network.bev_cols = kSize;
            c.epochs = 70;
            c.batch_size = 4;
            c.learning_rate = 2e-3;
            c.loss.cluster_counts = {4, 8, 16};
            c.loss.queue_capacity = 2048;
            c.loss.pixels_per_class = 256;
            c.loss.recluster_every_steps = 10;
            c.loss.warmup_epochs = 10;
            c.loss.negative_prototypes = 8;
            c.loss.kmeans_iterations = 10;
            c.threads = 1;  // robust on a shared CI machine (OpenMP spin-waits badly when oversubscribed)
            return c;
        }
    }  // namespace

    TEST(Trainer, SeparatesHeldOutTraversablePixels)
    {
        const std::string data_dir = test::writeSyntheticBevFolder(test::freshDir("train_data"), 20, kSize, 11);
        const std::string out = test::freshDir("train_out");
        const TrainingConfig config = tinyTraining();
        Trainer trainer(config, {data_dir}, out);
        std::int64_t calls = 0;
        TrainingProgress last;
        const TrainingResult result = trainer.run(false, [&](const TrainingProgress &p) {
            ++calls;
            last = p;
        });
        ASSERT_FALSE(result.diverged) << result.message;
        EXPECT_EQ(result.epochs_done, config.epochs);
        EXPECT_EQ(calls, result.steps);
        EXPECT_GE(result.steps, 200);  // 12 training frames / 4 = 3 steps per epoch, 70 epochs
        EXPECT_EQ(last.lambda, 1.0);
        EXPECT_GT(last.l_cluster, 0.0);
        EXPECT_GT(last.bevs_per_second, 0.0);
        for (const char *file : {"model.yaml", "weights.pt", "losses.csv", "loss_curve.png", "training.yaml",
                                 "checkpoint/optimizer.pt", "checkpoint/state.yaml"})
            EXPECT_TRUE(fs::is_regular_file(fs::path(out) / file)) << file;

        // The traversable mean of the training frames; scores of the held-out labelled pixels.
        const TraversabilityModel model = TraversabilityModel::load(out);
        const BevDataset data({data_dir}, config.network);
        const DatasetSplit split = data.splitByTime(config.train_fraction);
        at::Tensor mean = at::zeros({config.network.feature_dim});
        for (std::size_t i : split.train)
        {
            const BevSample s = data.load(i);
            const at::Tensor f = model.features(s.input).reshape({config.network.feature_dim, -1});
            const at::Tensor mask = s.label.reshape({-1}).eq(kLabelTraversable);
            mean += f.index({at::indexing::Slice(), mask}).sum(1);
        }
        mean = mean / mean.norm();
        std::vector<double> trav, untrav;
        for (std::size_t i : split.test)
        {
            const BevSample s = data.load(i);
            const at::Tensor f = model.features(s.input).reshape({config.network.feature_dim, -1});
            const at::Tensor score = at::matmul(mean, f);  // cosine: features are unit vectors
            const at::Tensor label = s.label.reshape({-1});
            const auto *sc = score.data_ptr<float>();
            const auto *lb = label.data_ptr<std::uint8_t>();
            for (int64_t k = 0; k < label.numel(); ++k)
            {
                if (lb[k] == kLabelTraversable)
                    trav.push_back(sc[k]);
                else if (lb[k] == kLabelNonTraversable)
                    untrav.push_back(sc[k]);
            }
        }
        ASSERT_FALSE(trav.empty());
        ASSERT_FALSE(untrav.empty());
        const double area = auroc(trav, untrav);
        std::cout << "held-out AUROC " << area << " (" << trav.size() << " traversable, " << untrav.size()
                  << " non-traversable pixels), " << result.bevs_per_second << " BEVs/s\n";
        EXPECT_GE(area, 0.9);
        fs::remove_all(data_dir);
        fs::remove_all(out);
    }

    TEST(Validation, RankAurocCountsTiesOneHalf)
    {
        // Pairs (positive, negative): (0.9, 0.5) 1, (0.9, 0.1) 1, (0.5, 0.5) 1/2, (0.5, 0.1) 1 -> 3.5 / 4.
        EXPECT_DOUBLE_EQ(rankAuroc({0.9f, 0.5f}, {0.5f, 0.1f}), 0.875);
        EXPECT_DOUBLE_EQ(rankAuroc({1.0f, 2.0f}, {0.0f}), 1.0);
        EXPECT_DOUBLE_EQ(rankAuroc({0.0f}, {1.0f, 2.0f}), 0.0);
        EXPECT_DOUBLE_EQ(rankAuroc({0.3f, 0.3f}, {0.3f}), 0.5);
        EXPECT_TRUE(std::isnan(rankAuroc({}, {1.0f})));
        EXPECT_TRUE(std::isnan(rankAuroc({1.0f}, {})));
    }

    // Validation on the held-out end of the training frames after every epoch: logged on each epoch's last row,
    // the best epoch's model saved, early stopping consistent with the patience.
    TEST(Trainer, ValidatesEveryEpochAndKeepsTheBestEpochsModel)
    {
        const std::string data_dir = test::writeSyntheticBevFolder(test::freshDir("val_data"), 10, 32, 9);
        const std::string out = test::freshDir("val_out");
        TrainingConfig config = tinyTraining();
        config.network.bev_rows = config.network.bev_cols = 32;
        config.epochs = 6;
        config.train_fraction = 0.9;       // 9 of 10 frames ...
        config.validation_fraction = 0.3;  // ... of which the last 3 validate
        config.early_stopping_patience = 2;
        config.loss.warmup_epochs = 1;  // epochs 2.. compete (lambda = 1)
        Trainer trainer(config, {data_dir}, out);
        ASSERT_EQ(trainer.validationFrames().size(), 3u);
        std::vector<double> seen;
        const TrainingResult result = trainer.run(false, [&](const TrainingProgress &p) { seen.push_back(p.validation_auroc); });
        ASSERT_FALSE(result.diverged) << result.message;
        std::cout << result.message << "\n";
        EXPECT_TRUE(std::isnan(seen.front()));  // nothing validated before the first epoch ends
        ASSERT_GE(result.best_epoch, 2);  // not the warm-up epoch
        EXPECT_LE(result.best_epoch, result.epochs_done);
        EXPECT_GE(result.best_validation_auroc, 0.0);
        EXPECT_LE(result.best_validation_auroc, 1.0);
        if (result.stopped_early)
            EXPECT_LT(result.epochs_done, config.epochs);
        else
            EXPECT_EQ(result.epochs_done, config.epochs);

        // losses.csv: a validation AUROC on the last row of every epoch and nowhere else; the best is the maximum.
        std::ifstream losses(fs::path(out) / "losses.csv");
        std::string line;
        std::getline(losses, line);
        EXPECT_EQ(line, "epoch,step,lambda,l_contrast,l_cluster,l_unlabel,loss,lr,val_auroc,l_colour");
        std::vector<std::pair<int, std::string>> rows;
        while (std::getline(losses, line))
        {
            std::vector<std::string> fields;
            std::istringstream row(line);
            for (std::string field; std::getline(row, field, ',');)
                fields.push_back(field);
            ASSERT_EQ(fields.size(), 10u) << line;
            rows.emplace_back(std::stoi(fields[0]), fields[8]);
        }
        ASSERT_FALSE(rows.empty());
        double best = -1;
        int validated = 0;
        std::vector<double> per_epoch;
        for (std::size_t i = 0; i < rows.size(); ++i)
        {
            const bool epoch_end = i + 1 == rows.size() || rows[i + 1].first != rows[i].first;
            EXPECT_EQ(!rows[i].second.empty(), epoch_end) << "row " << i;
            if (!rows[i].second.empty())
            {
                if (rows[i].first >= config.loss.warmup_epochs)  // past the warm-up: competes for the best
                    best = std::max(best, std::stod(rows[i].second));
                per_epoch.push_back(std::stod(rows[i].second));
                ++validated;
            }
        }
        EXPECT_EQ(validated, result.epochs_done);
        EXPECT_NEAR(best, result.best_validation_auroc, 1e-6);
        // The saved epoch is the latest within 1e-4 of the best; early stopping counts from the last real gain.
        ASSERT_EQ(per_epoch.size(), static_cast<std::size_t>(result.epochs_done));
        EXPECT_GE(per_epoch[result.best_epoch - 1], best - 1e-4 - 1e-6);
        for (int e = result.best_epoch + 1; e <= result.epochs_done; ++e)
            EXPECT_LT(per_epoch[e - 1], best - 1e-4 + 1e-6) << "epoch " << e;
        if (result.stopped_early)
        {
            int improved = 0;
            double so_far = -1;
            for (int e = config.loss.warmup_epochs + 1; e <= result.epochs_done; ++e)
                if (improved == 0 || per_epoch[e - 1] > so_far + 1e-4)
                {
                    improved = e;
                    so_far = std::max(so_far, per_epoch[e - 1]);
                }
                else
                    so_far = std::max(so_far, per_epoch[e - 1]);
            EXPECT_EQ(result.epochs_done - improved, config.early_stopping_patience);
        }

        // The saved model is the best epoch's: the same weights as checkpoint/best.
        const auto weightsLine = [](const fs::path &model_yaml) {
            std::ifstream in(model_yaml);
            for (std::string l; std::getline(in, l);)
                if (l.find("weights_fnv1a") != std::string::npos)
                    return l;
            return std::string("none");
        };
        EXPECT_EQ(weightsLine(fs::path(out) / "model.yaml"), weightsLine(fs::path(out) / "checkpoint/best/model.yaml"));
        EXPECT_NE(weightsLine(fs::path(out) / "model.yaml"), "none");
        std::ifstream state(fs::path(out) / "checkpoint/state.yaml");
        const std::string state_text((std::istreambuf_iterator<char>(state)), std::istreambuf_iterator<char>());
        EXPECT_NE(state_text.find("best_epoch: " + std::to_string(result.best_epoch)), std::string::npos) << state_text;

        config.validation_fraction = 0.0;
        EXPECT_NE(config.validate().find("early_stopping_patience"), std::string::npos);
        fs::remove_all(data_dir);
        fs::remove_all(out);
    }

    // Validate before work: training frames whose index says they hold no traversable label are refused at once
    // (naming the column), before any folder or epoch; an index without the column is read as before.
    TEST(Trainer, RefusesTrainingFramesWithoutATraversableLabel)
    {
        const std::string data_dir = test::writeSyntheticBevFolder(test::freshDir("no_positive"), 5, kSize, 9);
        std::ofstream(data_dir + "/index.csv")
            << "stem,stamp,traversable_cells\n000000,0.0,0\n000001,0.1,0\n000002,0.2,0\n000003,0.3,0\n000004,0.4,0\n";
        const std::string out = test::freshDir("no_positive_out") + "/model";
        try
        {
            Trainer trainer(tinyTraining(), {data_dir}, out);
            FAIL() << "accepted training frames without a traversable label";
        }
        catch (const InputError &e)
        {
            EXPECT_NE(std::string(e.what()).find("no traversable label"), std::string::npos) << e.what();
        }
        EXPECT_FALSE(std::filesystem::exists(out));
        std::ofstream(data_dir + "/index.csv")
            << "stem,stamp,traversable_cells\n000000,0.0,0\n000001,0.1,12\n000002,0.2,0\n000003,0.3,0\n000004,0.4,0\n";
        EXPECT_NO_THROW(Trainer(tinyTraining(), {data_dir}, out));
        std::ofstream(data_dir + "/index.csv") << "stem,stamp,traversable_cells\n000000,0.0,-3\n";
        EXPECT_THROW(Trainer(tinyTraining(), {data_dir}, out), InputError);
    }

    // Colour dropout: with probability 1 a box of at least 30 % of each side loses R, G, B and the coloured flag;
    // geometry, labels and the observed mask stay; with probability 0, or on RGB-only input, nothing changes.
    TEST(Augmentation, ColourDropoutRemovesTheColourOfABoxAndNothingElse)
    {
        AugmentationConfig a;
        a.flips = a.rotations = false;
        a.brightness = a.contrast = 0.0;
        a.colour_dropout = 1.0;
        BevSample original;
        original.input = at::rand({9, 40, 50}) * 0.5 + 0.25;
        original.input.select(0, kColouredChannel).fill_(1.0);
        original.label = at::randint(0, 256, {40, 50}, at::kByte);
        original.observed = at::ones({40, 50}, at::kBool);
        std::mt19937_64 rng(3);
        for (int trial = 0; trial < 20; ++trial)
        {
            BevSample sample{original.input.clone(), original.label.clone(), original.observed.clone()};
            augment(sample, a, rng);
            const at::Tensor dropped = sample.input.select(0, kColouredChannel).eq(0);
            const double cells = dropped.sum().item<double>();
            EXPECT_GE(cells, 0.3 * 40 * 0.3 * 50 - 1e-9) << "trial " << trial;
            for (int c = 0; c < 3; ++c)  // R, G, B are 0 exactly where the flag is
            {
                EXPECT_TRUE(sample.input.select(0, c).eq(0).equal(dropped)) << "channel " << c;
            }
            EXPECT_TRUE(sample.input.slice(0, 3, 8).equal(original.input.slice(0, 3, 8)));  // geometry
            EXPECT_TRUE(sample.label.equal(original.label));
            EXPECT_TRUE(sample.observed.equal(original.observed));
            // A box: its rows and its columns are contiguous ranges, and every cell in their product is dropped.
            const at::Tensor rows = dropped.any(1).nonzero().squeeze(1), cols = dropped.any(0).nonzero().squeeze(1);
            EXPECT_EQ(cells, static_cast<double>(rows.size(0) * cols.size(0)));
            EXPECT_EQ(rows[-1].item<int64_t>() - rows[0].item<int64_t>() + 1, rows.size(0));
        }
        a.colour_dropout = 0.0;
        BevSample kept{original.input.clone(), original.label.clone(), original.observed.clone()};
        augment(kept, a, rng);
        EXPECT_TRUE(kept.input.equal(original.input));
        a.colour_dropout = 1.0;
        BevSample rgb_only{original.input.slice(0, 0, 3).clone(), original.label.clone(), original.observed.clone()};
        augment(rgb_only, a, rng);
        EXPECT_TRUE(rgb_only.input.equal(original.input.slice(0, 0, 3)));
        a.colour_dropout = 1.5;
        EXPECT_NE(a.validate().find("augmentation.colour_dropout"), std::string::npos);
    }

    TEST(ColourInvariance, IsZeroForANetworkBlindToColourAndPositiveForOneThatSeesIt)
    {
        at::manual_seed(5);
        NetworkConfig config = tinyTraining().network;
        config.channels = InputChannels::RgbAndGeometry;
        TraversabilityNet net(config);
        net->train();
        at::Tensor input = at::rand({2, 9, kSize, kSize});
        input.select(1, kColouredChannel).fill_(1.0);
        at::Generator generator = at::detail::createCPUGenerator(11);
        const auto loss = [&] {
            const at::Tensor features = net->forward(input).permute({0, 2, 3, 1}).reshape({-1, config.feature_dim});
            return colourInvarianceLoss(net, input, features, 512, generator);
        };
        const at::Tensor seeing = loss();
        EXPECT_GT(seeing.item<double>(), 1e-4);  // the untrained network's features depend on colour
        EXPECT_LE(seeing.item<double>(), 2.0);   // 1 - cosine of unit rows
        seeing.backward();
        bool any_gradient = false;
        for (const at::Tensor &p : net->parameters())
            any_gradient = any_gradient || (p.grad().defined() && p.grad().abs().sum().item<double>() > 0.0);
        EXPECT_TRUE(any_gradient);
        {
            // Blind to colour: the weights on R, G, B and "coloured" of the two convolutions that see the input (the
            // stem, and the full-resolution decoder stage, whose skip connection is the input itself, its last 9
            // channels) are 0, so removing the colour changes nothing (batch norm included: the same activations
            // give the same statistics).
            at::NoGradGuard no_grad;
            int zeroed = 0;
            for (auto &named : net->named_parameters())
            {
                at::Tensor &p = named.value();
                const bool stem = named.key().find("encoder.stem.") == 0;
                const bool full_resolution = named.key().find("decoder.up0.0.") == 0;
                if (p.dim() != 4 || !(stem || full_resolution))
                    continue;
                const int64_t first_input = p.size(1) - 9;
                p.slice(1, first_input, first_input + 3).zero_();
                p.select(1, first_input + kColouredChannel).zero_();
                ++zeroed;
            }
            ASSERT_EQ(zeroed, 2);
        }
        EXPECT_NEAR(loss().item<double>(), 0.0, 1e-5);
        // No coloured cell: nothing to compare, an attached 0.
        input.select(1, kColouredChannel).zero_();
        const at::Tensor none = loss();
        EXPECT_EQ(none.item<double>(), 0.0);
        EXPECT_TRUE(none.requires_grad());

        TrainingConfig rgb_only = tinyTraining();
        rgb_only.loss.colour_invariance = 1.0;
        rgb_only.network.channels = InputChannels::Rgb;
        EXPECT_NE(rgb_only.validate().find("loss.colour_invariance"), std::string::npos);
        rgb_only.network.channels = InputChannels::RgbAndGeometry;
        EXPECT_EQ(rgb_only.validate(), "");
        rgb_only.loss.colour_invariance = -1.0;
        EXPECT_NE(rgb_only.validate().find("loss.colour_invariance"), std::string::npos);
    }

    TEST(Trainer, ResumesFromTheCheckpoint)
    {
        const std::string data_dir = test::writeSyntheticBevFolder(test::freshDir("resume_data"), 10, 32, 5);
        const std::string out = test::freshDir("resume_out");
        TrainingConfig config = tinyTraining();
        config.network.bev_rows = config.network.bev_cols = 32;
        config.epochs = 2;
        const TrainingResult first = Trainer(config, {data_dir}, out).run(false);
        ASSERT_FALSE(first.diverged);
        EXPECT_EQ(first.epochs_done, 2);
        config.epochs = 3;
        const TrainingResult second = Trainer(config, {data_dir}, out).run(true);
        EXPECT_EQ(second.epochs_done, 3);
        EXPECT_EQ(second.steps, first.steps / 2 * 3);
        std::ifstream losses(fs::path(out) / "losses.csv");
        const auto rows = std::count(std::istreambuf_iterator<char>(losses), std::istreambuf_iterator<char>(), '\n');
        EXPECT_EQ(rows, 1 + second.steps);
        // Another config cannot resume this run (more epochs can): the message names the setting.
        TrainingConfig other = config;
        other.learning_rate *= 2.0;
        try
        {
            Trainer(other, {data_dir}, out).run(true);
            ADD_FAILURE() << "resumed with another learning rate";
        }
        catch (const InputError &e)
        {
            EXPECT_NE(std::string(e.what()).find("learning_rate"), std::string::npos) << e.what();
        }
        config.network.feature_dim = 8;
        EXPECT_THROW(Trainer(config, {data_dir}, out).run(true), InputError);
        EXPECT_THROW(Trainer(config, {data_dir}, test::freshDir("resume_empty")).run(true), InputError);
        fs::remove_all(data_dir);
        fs::remove_all(out);
    }

    // Table II's ablations: a switched-off term is exactly zero in every logged step; without L1 lambda is 1.
    TEST(Trainer, LossTermsSwitchOffForTheAblations)
    {
        const std::string data_dir = test::writeSyntheticBevFolder(test::freshDir("ablation_data"), 10, 32, 7);
        TrainingConfig config = tinyTraining();
        config.network.bev_rows = config.network.bev_cols = 32;
        config.epochs = 2;
        config.loss.warmup_epochs = 4;
        const auto run = [&](bool contrast, bool cluster, bool unlabel) {
            config.loss.use_contrast = contrast;
            config.loss.use_cluster = cluster;
            config.loss.use_unlabel = unlabel;
            std::vector<TrainingProgress> steps;
            const std::string out = test::freshDir("ablation_out");
            const TrainingResult result =
                Trainer(config, {data_dir}, out).run(false, [&](const TrainingProgress &p) { steps.push_back(p); });
            EXPECT_FALSE(result.diverged) << result.message;
            std::filesystem::remove_all(out);
            return steps;
        };
        for (const TrainingProgress &p : run(true, false, false))  // L1 only
        {
            EXPECT_EQ(p.l_cluster, 0.0);
            EXPECT_EQ(p.l_unlabel, 0.0);
            EXPECT_LT(p.lambda, 1.0);
        }
        const std::vector<TrainingProgress> without_l1 = run(false, true, true);  // L2 + L3
        ASSERT_FALSE(without_l1.empty());
        for (const TrainingProgress &p : without_l1)
        {
            EXPECT_EQ(p.l_contrast, 0.0);
            EXPECT_EQ(p.lambda, 1.0);
        }
        EXPECT_GT(without_l1.back().l_cluster, 0.0);
        config.loss.use_contrast = config.loss.use_cluster = config.loss.use_unlabel = false;
        EXPECT_NE(config.loss.validate().find("at least one"), std::string::npos);
        std::filesystem::remove_all(data_dir);
    }

    TEST(TrainingConfig, ReadsTheShippedConfigsAndRejectsTypos)
    {
        const TrainingConfig paper = loadTrainingConfig(std::string(TRAV_SOURCE_DIR) + "/configs/paper.yaml");
        EXPECT_EQ(paper.network.backbone, Backbone::ResNet34);
        EXPECT_EQ(paper.epochs, 60);
        EXPECT_EQ(paper.batch_size, 4);
        EXPECT_DOUBLE_EQ(paper.learning_rate, 1e-4);
        EXPECT_DOUBLE_EQ(paper.loss.tau, 0.05);
        EXPECT_EQ(paper.loss.cluster_counts, (std::vector<int>{50, 100, 500}));
        EXPECT_EQ(paper.loss.warmup_epochs, 60);
        EXPECT_NO_THROW(loadTrainingConfig(std::string(TRAV_SOURCE_DIR) + "/configs/cpu.yaml"));
        const std::string dir = test::freshDir("config");
        std::ofstream(dir + "/typo.yaml") << "loss:\n  tua: 0.1\n";
        EXPECT_THROW(loadTrainingConfig(dir + "/typo.yaml"), InputError);
        std::ofstream(dir + "/bad.yaml") << "training:\n  epochs: -3\n";
        EXPECT_THROW(loadTrainingConfig(dir + "/bad.yaml"), InputError);
        std::ofstream(dir + "/ablation.yaml") << "loss:\n  use_cluster: false\n  use_unlabel: false\n";
        const TrainingConfig l1_only = loadTrainingConfig(dir + "/ablation.yaml");
        EXPECT_TRUE(l1_only.loss.use_contrast);
        EXPECT_FALSE(l1_only.loss.use_cluster);
        EXPECT_FALSE(l1_only.loss.use_unlabel);
        // toYaml() reads back.
        std::ofstream(dir + "/round.yaml") << toYaml(paper);
        EXPECT_EQ(loadTrainingConfig(dir + "/round.yaml").network.backbone, Backbone::ResNet34);
        fs::remove_all(dir);
    }
}  // namespace trav::learning
