// The two baselines of the paper's Table I: V-STRONG's region labels (SLIC masks), the autoencoder's network,
// error mapping (hand values), saved model, and both trainings on the generated BEV folder.
#include "trav/learning/BevDataset.h"
#include "trav/learning/ReconstructionNet.h"
#include "trav/learning/RegionMasks.h"
#include "trav/learning/Trainer.h"
#include "trav/learning/TrainingConfig.h"
#include "trav/learning/TraversabilityModel.h"

#include "SyntheticBevData.h"

#include "trav/core/Error.h"

#include <ATen/ATen.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <numeric>

namespace trav::learning
{
    namespace
    {
        namespace fs = std::filesystem;

        /// [3, H, W] RGB: left half one colour, right half another, the first `blank_rows` rows uncoloured.
        at::Tensor twoHalves(int size, int blank_rows)
        {
            at::Tensor rgb = at::zeros({3, size, size});
            rgb.index_put_({at::indexing::Slice(), at::indexing::Slice(blank_rows, size), at::indexing::Slice(0, size / 2)},
                           at::tensor({0.2f, 0.6f, 0.3f}).view({3, 1, 1}));
            rgb.index_put_({at::indexing::Slice(), at::indexing::Slice(blank_rows, size), at::indexing::Slice(size / 2, size)},
                           at::tensor({0.7f, 0.7f, 0.7f}).view({3, 1, 1}));
            return rgb;
        }

        TrainingConfig tinyBaseline(TrainingMethod method, int size)
        {
            TrainingConfig c;
            c.method = method;
            c.network.base_width = 8;
            c.network.feature_dim = 16;
            c.network.bev_rows = c.network.bev_cols = size;
            c.epochs = 30;
            c.batch_size = 4;
            c.learning_rate = 2e-3;
            c.loss.pixels_per_class = 256;
            c.loss.warmup_epochs = 0;
            if (method == TrainingMethod::JungMaskContrast)
                c.loss.use_cluster = c.loss.use_unlabel = false;
            c.threads = 1;
            return c;
        }
    }  // namespace

    TEST(RegionLabels, ARegionTheTrackTouchesIsPositiveAndTheOthersNegative)
    {
        constexpr int kSize = 40, kBlank = 4;
        const at::Tensor rgb = twoHalves(kSize, kBlank);
        at::Tensor label = at::full({kSize, kSize}, static_cast<int64_t>(kLabelUnlabelled), at::kByte);
        for (int r = 10; r < 30; ++r)
            label[r][8] = static_cast<int64_t>(kLabelTraversable);  // a track down the left half
        label[20][30] = static_cast<int64_t>(kLabelNonTraversable);  // an obstacle label: V-STRONG ignores it
        RegionMaskOptions options;
        options.region_size = 10;
        const at::Tensor out = regionLabels(rgb, label, options);
        ASSERT_EQ(out.sizes(), label.sizes());
        const auto *o = out.data_ptr<std::uint8_t>();
        const auto *in = label.data_ptr<std::uint8_t>();
        // Region ids, for the per-region property.
        cv::Mat colour(kSize, kSize, CV_8UC3), coloured(kSize, kSize, CV_8UC1);
        for (int r = 0; r < kSize; ++r)
            for (int c = 0; c < kSize; ++c)
            {
                const bool has = r >= kBlank;
                coloured.at<std::uint8_t>(r, c) = has ? 255 : 0;
                colour.at<cv::Vec3b>(r, c) = !has ? cv::Vec3b(0, 0, 0) : c < kSize / 2 ? cv::Vec3b(77, 153, 51) : cv::Vec3b(179, 179, 179);
            }
        const cv::Mat regions = bevRegions(colour, coloured, options);
        std::map<int, int> value_of_region;
        int positives = 0, negatives = 0;
        for (int r = 0; r < kSize; ++r)
            for (int c = 0; c < kSize; ++c)
            {
                const int k = r * kSize + c;
                if (r < kBlank)
                {
                    EXPECT_EQ(o[k], kLabelUnlabelled) << r << "," << c;  // no colour, no region
                    EXPECT_EQ(regions.at<int>(r, c), -1);
                    continue;
                }
                if (in[k] == kLabelTraversable)
                {
                    EXPECT_EQ(o[k], kLabelTraversable);  // the track itself is positive
                }
                if (c >= kSize / 2)
                {
                    EXPECT_EQ(o[k], kLabelNonTraversable) << r << "," << c;  // no track touches the right half
                }
                const auto [it, fresh] = value_of_region.emplace(regions.at<int>(r, c), o[k]);
                EXPECT_EQ(it->second, o[k]) << "one label per region";
                (o[k] == kLabelTraversable ? positives : negatives) += 1;
            }
        EXPECT_GT(positives, 20);  // more than the 20 track cells: whole regions
        EXPECT_GT(negatives, kSize * (kSize - kBlank) / 2 - 1);

        // One region covering everything coloured: a single track cell makes all of it positive.
        options.region_size = 64;
        const at::Tensor uniform = at::full({3, 16, 16}, 0.5f);
        at::Tensor one = at::full({16, 16}, static_cast<int64_t>(kLabelUnlabelled), at::kByte);
        one[3][3] = static_cast<int64_t>(kLabelTraversable);
        EXPECT_TRUE(regionLabels(uniform, one, options).eq(static_cast<int64_t>(kLabelTraversable)).all().item<bool>());
        options.region_size = 1;
        EXPECT_THROW(regionLabels(uniform, one, options), InputError);
        EXPECT_THROW(regionLabels(at::zeros({3, 8, 8}), one, RegionMaskOptions{}), InputError);
    }

    TEST(ErrorSurvival, IsTheFractionOfTrainingErrorsAtOrAbove)
    {
        std::vector<float> samples;
        for (int i = 100; i >= 0; --i)
            samples.push_back(static_cast<float>(i));  // 0..100: the quantiles are exactly 0, 1, ..., 100
        const ErrorSurvival mapping = ErrorSurvival::fromSamples(samples);
        for (int i = 0; i <= 100; ++i)
            EXPECT_FLOAT_EQ(mapping.quantiles()[static_cast<std::size_t>(i)], static_cast<float>(i));
        EXPECT_FLOAT_EQ(mapping(-1.0f), 1.0f);
        EXPECT_FLOAT_EQ(mapping(0.0f), 1.0f);
        EXPECT_FLOAT_EQ(mapping(50.0f), 0.5f);
        EXPECT_FLOAT_EQ(mapping(25.5f), 0.745f);
        EXPECT_FLOAT_EQ(mapping(100.0f), 0.0f);
        EXPECT_FLOAT_EQ(mapping(1e9f), 0.0f);
        float previous = 1.0f;
        for (float e = -5.0f; e < 110.0f; e += 0.37f)
        {
            EXPECT_LE(mapping(e), previous);
            previous = mapping(e);
        }
        const at::Tensor errors = at::tensor({-1.0f, 50.0f, 25.5f, 200.0f});
        const at::Tensor t = mapping(errors);
        for (int i = 0; i < 4; ++i)
            EXPECT_FLOAT_EQ(t[i].item<float>(), mapping(errors[i].item<float>()));
        // All errors equal: below them 1, at or above 0.
        const ErrorSurvival flat = ErrorSurvival::fromSamples({2.0f, 2.0f, 2.0f});
        EXPECT_FLOAT_EQ(flat(1.0f), 1.0f);
        EXPECT_FLOAT_EQ(flat(2.0f), 0.0f);
        EXPECT_THROW(ErrorSurvival::fromSamples({}), InputError);
        EXPECT_THROW(ErrorSurvival::fromSamples({1.0f, std::nanf("")}), InputError);
        std::vector<float> decreasing(ErrorSurvival::kQuantiles, 1.0f);
        decreasing[7] = 0.5f;
        EXPECT_THROW(ErrorSurvival::fromQuantiles(decreasing, "test"), InputError);
        EXPECT_THROW(ErrorSurvival::fromQuantiles({1.0f, 2.0f}, "test"), InputError);
    }

    TEST(ReconstructionModel, SavesLoadsAndRejectsCorruptFiles)
    {
        NetworkConfig config;
        config.base_width = 4;
        config.channels = InputChannels::RgbAndGeometry;
        config.bev_rows = 40;
        config.bev_cols = 36;
        ReconstructionNet net(config);
        net->eval();
        const at::Tensor input = at::rand({2, 9, 40, 36});
        at::Tensor reconstruction;
        {
            at::NoGradGuard no_grad;
            reconstruction = net->forward(input);
        }
        EXPECT_EQ(reconstruction.sizes(), input.sizes());
        const at::Tensor errors = reconstructionError(reconstruction, input);
        EXPECT_EQ(errors.sizes(), (std::vector<int64_t>{2, 40, 36}));
        EXPECT_NEAR(errors[1][3][5].item<float>(), (reconstruction[1].select(1, 3).select(1, 5) -
                                                    input[1].select(1, 3).select(1, 5)).square().mean().item<float>(), 1e-6);

        const std::string dir = test::freshDir("autoencoder_model");
        std::vector<float> samples(500);
        for (std::size_t i = 0; i < samples.size(); ++i)
            samples[i] = 0.001f * static_cast<float>(i);
        saveReconstructionModel(net, ErrorSurvival::fromSamples(samples), dir);
        EXPECT_TRUE(isReconstructionModel(dir));
        const ReconstructionModel model = ReconstructionModel::load(dir);
        EXPECT_TRUE(model.errors(input).allclose(errors, 1e-5, 1e-6));
        const at::Tensor t = model.traversability(input[0]);
        EXPECT_EQ(t.sizes(), (std::vector<int64_t>{40, 36}));
        EXPECT_TRUE(t.ge(0).all().item<bool>() && t.le(1).all().item<bool>());
        EXPECT_THROW(model.errors(at::rand({3, 40, 36})), InputError);  // RGB into a 9-channel model
        EXPECT_THROW(TraversabilityModel::load(dir), InputError);       // not a trav-model/1 folder

        {
            std::fstream weights(fs::path(dir) / "weights.pt", std::ios::in | std::ios::out | std::ios::binary);
            weights.seekp(200);
            weights.put('\x5a');
        }
        try
        {
            ReconstructionModel::load(dir);
            ADD_FAILURE() << "a corrupted weights file loaded";
        }
        catch (const InputError &e)
        {
            EXPECT_NE(std::string(e.what()).find("weights.pt"), std::string::npos) << e.what();
        }
        fs::remove_all(dir);
        EXPECT_FALSE(isReconstructionModel(dir));
    }

    TEST(BaselineTraining, TheAutoencoderReconstructsTraversedCellsBetterThanTheRest)
    {
        constexpr int kSize = 48;
        const std::string data = test::writeSyntheticBevFolder(test::freshDir("schmid_data"), 20, kSize, 11);
        const std::string out = test::freshDir("schmid_out");
        const TrainingConfig config = tinyBaseline(TrainingMethod::SchmidAutoencoder, kSize);
        std::vector<double> losses;
        const TrainingResult result =
            Trainer(config, {data}, out).run(false, [&](const TrainingProgress &p) { losses.push_back(p.loss); });
        ASSERT_FALSE(result.diverged) << result.message;
        ASSERT_GE(losses.size(), 20u);
        const auto mean = [](auto first, auto last) { return std::accumulate(first, last, 0.0) / std::distance(first, last); };
        EXPECT_LT(mean(losses.end() - 5, losses.end()), 0.5 * mean(losses.begin(), losses.begin() + 5));
        for (const char *file : {"model.yaml", "weights.pt", "losses.csv", "loss_curve.png", "training.yaml"})
            EXPECT_TRUE(fs::is_regular_file(fs::path(out) / file)) << file;
        EXPECT_THROW(Trainer(config, {data}, out).run(true), InputError);  // no resume for the baseline

        // Held-out frames: traversable-labelled cells score higher than non-traversable ones on average.
        const ReconstructionModel model = ReconstructionModel::load(out);
        const BevDataset dataset({data}, config.network);
        double trav = 0, untrav = 0;
        std::int64_t n_trav = 0, n_untrav = 0;
        for (std::size_t i : dataset.splitByTime(config.train_fraction).test)
        {
            const BevSample s = dataset.load(i);
            const at::Tensor t = model.traversability(s.input);
            trav += t.masked_select(s.label.eq(kLabelTraversable)).sum().item<double>();
            n_trav += s.label.eq(kLabelTraversable).sum().item<std::int64_t>();
            untrav += t.masked_select(s.label.eq(kLabelNonTraversable)).sum().item<double>();
            n_untrav += s.label.eq(kLabelNonTraversable).sum().item<std::int64_t>();
        }
        ASSERT_GT(n_trav, 0);
        ASSERT_GT(n_untrav, 0);
        std::cout << "autoencoder: mean T on held-out traversable " << trav / n_trav << ", non-traversable "
                  << untrav / n_untrav << "\n";
        EXPECT_GT(trav / n_trav, untrav / n_untrav + 0.1);
        fs::remove_all(data);
        fs::remove_all(out);
    }

    TEST(BaselineTraining, VStrongTrainsTheContrastTermOnRegionLabelsOnly)
    {
        constexpr int kSize = 32;
        const std::string data = test::writeSyntheticBevFolder(test::freshDir("jung_data"), 10, kSize, 5);
        const std::string out = test::freshDir("jung_out");
        TrainingConfig config = tinyBaseline(TrainingMethod::JungMaskContrast, kSize);
        config.epochs = 3;
        std::vector<TrainingProgress> steps;
        const TrainingResult result =
            Trainer(config, {data}, out).run(false, [&](const TrainingProgress &p) { steps.push_back(p); });
        ASSERT_FALSE(result.diverged) << result.message;
        ASSERT_FALSE(steps.empty());
        for (const TrainingProgress &p : steps)
        {
            EXPECT_GT(p.l_contrast, 0.0);
            EXPECT_EQ(p.l_cluster, 0.0);
            EXPECT_EQ(p.l_unlabel, 0.0);
        }
        EXPECT_NO_THROW(TraversabilityModel::load(out));
        // The config states the method and the terms; prototype terms on are a config error.
        std::ifstream yaml(fs::path(out) / "training.yaml");
        const std::string text((std::istreambuf_iterator<char>(yaml)), std::istreambuf_iterator<char>());
        EXPECT_NE(text.find("method: jung-mask-contrast"), std::string::npos) << text;
        config.loss.use_cluster = true;
        EXPECT_NE(config.validate().find("jung-mask-contrast"), std::string::npos);
        fs::remove_all(data);
        fs::remove_all(out);
    }

    TEST(TrainingConfig, ReadsTheMethodAndTheBaselineSection)
    {
        const std::string dir = test::freshDir("baseline_config");
        const std::string file = (fs::path(dir) / "c.yaml").string();
        std::ofstream(file) << "training: {method: schmid-autoencoder}\nbaseline: {region_size: 3.0, error_samples_per_frame: 9}\n";
        const TrainingConfig c = loadTrainingConfig(file);
        EXPECT_EQ(c.method, TrainingMethod::SchmidAutoencoder);
        EXPECT_DOUBLE_EQ(c.baseline.region_size, 3.0);
        EXPECT_EQ(c.baseline.error_samples_per_frame, 9);
        std::ofstream(file) << toYaml(c);
        EXPECT_EQ(loadTrainingConfig(file).method, TrainingMethod::SchmidAutoencoder);
        std::ofstream(file) << "training: {method: sam}\n";
        EXPECT_THROW(loadTrainingConfig(file), InputError);
        // Messages name the file and the field's path (src/common/YamlFields.h, the reader io and drive use).
        const auto message_of = [&file](const std::string &text) {
            std::ofstream(file) << text;
            try
            {
                loadTrainingConfig(file);
            }
            catch (const InputError &e)
            {
                return std::string(e.what());
            }
            return std::string("(no error)");
        };
        const std::string typo = message_of("baseline: {region_sise: 3.0}\n");
        EXPECT_NE(typo.find(file + ": field 'baseline.region_sise': unknown field"), std::string::npos) << typo;
        EXPECT_NE(typo.find("region_size"), std::string::npos) << typo;  // the fields it knows
        const std::string wrong = message_of("loss: {tau: [1, 2]}\n");
        EXPECT_NE(wrong.find(file + ": field 'loss.tau': wrong value"), std::string::npos) << wrong;
        const std::string section = message_of("losses: {tau: 0.1}\n");
        EXPECT_NE(section.find("field 'losses': unknown field"), std::string::npos) << section;
        const std::string not_a_map = message_of("loss: 3\n");
        EXPECT_NE(not_a_map.find("field 'loss': wrong type: expected a mapping"), std::string::npos) << not_a_map;
        std::ofstream(file) << "training: {method: jung-mask-contrast}\n";  // prototype terms still on
        EXPECT_THROW(loadTrainingConfig(file), InputError);
        fs::remove_all(dir);
    }
}  // namespace trav::learning
