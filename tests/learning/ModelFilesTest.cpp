// Saved models: round trip, and clear errors for corrupted, truncated and mismatched files.
#include "trav/learning/ModelFiles.h"
#include "trav/learning/TraversabilityModel.h"
#include "trav/learning/TraversabilityNet.h"

#include "SyntheticBevData.h"

#include "trav/core/Error.h"

#include <ATen/ATen.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

namespace trav::learning
{
    namespace
    {
        namespace fs = std::filesystem;

        NetworkConfig tinyConfig()
        {
            NetworkConfig c;
            c.base_width = 8;
            c.feature_dim = 8;
            c.bev_rows = 37;  // odd sizes: the decoder resizes to each skip connection
            c.bev_cols = 45;
            return c;
        }

        std::string savedTinyModel(const std::string &name, TraversabilityNet *keep = nullptr)
        {
            at::manual_seed(3);
            TraversabilityNet net(tinyConfig());
            // Non-trivial batch-norm statistics, so that folding them is tested.
            net->train();
            {
                at::NoGradGuard no_grad;
                for (int i = 0; i < 3; ++i)
                    net->forward(at::rand({2, 3, 37, 45}) * 2.0);
            }
            net->eval();
            const std::string dir = test::freshDir(name);
            saveModel(net, dir);
            if (keep)
                *keep = net;
            return dir;
        }

        std::string readAll(const std::string &path)
        {
            std::ifstream in(path, std::ios::binary);
            std::ostringstream s;
            s << in.rdbuf();
            return s.str();
        }

        void writeAll(const std::string &path, const std::string &bytes)
        {
            std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
        }

        /// FNV-1a 64 of a file, as model.yaml records it (16 hex digits).
        std::string fnv1a64(const std::string &path)
        {
            std::uint64_t hash = 14695981039346656037ull;
            for (unsigned char byte : readAll(path))
            {
                hash ^= byte;
                hash *= 1099511628211ull;
            }
            char text[17];
            std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(hash));
            return text;
        }

        std::string errorOf(const std::function<void()> &f)
        {
            try
            {
                f();
            }
            catch (const InputError &e)
            {
                return e.what();
            }
            return "(no InputError)";
        }
    }  // namespace

    TEST(TraversabilityNet, KeepsTheInputSizeAndGivesUnitFeatures)
    {
        at::manual_seed(1);
        NetworkConfig config = tinyConfig();
        config.backbone = Backbone::ResNet34;
        config.channels = InputChannels::RgbAndGeometry;
        TraversabilityNet net(config);
        const at::Tensor y = net->forward(at::rand({2, 9, 37, 45}));
        EXPECT_EQ(y.sizes(), (at::IntArrayRef{2, 8, 37, 45}));
        EXPECT_TRUE(at::allclose(y.norm(2, {1}), at::ones({2, 37, 45}), 1e-4, 1e-5));
        EXPECT_THROW(net->forward(at::rand({1, 3, 37, 45})), InputError);
    }

    TEST(TraversabilityNet, ForwardOf300x300)
    {
        NetworkConfig config;
        config.base_width = 8;
        TraversabilityNet net(config);
        net->eval();
        at::NoGradGuard no_grad;
        EXPECT_EQ(net->forward(at::rand({1, 3, 300, 300})).sizes(), (at::IntArrayRef{1, 16, 300, 300}));
    }

    TEST(ModelFiles, RoundTripGivesTheSameFeatures)
    {
        TraversabilityNet net(tinyConfig());
        const std::string dir = savedTinyModel("roundtrip", &net);
        const NetworkConfig read = readModelConfig(dir);
        EXPECT_EQ(read.bev_rows, 37);
        EXPECT_EQ(read.feature_dim, 8);
        const at::Tensor bev = at::rand({3, 37, 45});
        at::Tensor expected;
        {
            at::NoGradGuard no_grad;
            expected = net->forward(bev.unsqueeze(0)).squeeze(0);
        }
        for (bool fuse : {false, true})
        {
            InferenceOptions options;
            options.fuse_batch_norm = fuse;
            const TraversabilityModel model = TraversabilityModel::load(dir, options);
            const at::Tensor features = model.features(bev);
            EXPECT_EQ(features.sizes(), (at::IntArrayRef{8, 37, 45}));
            EXPECT_TRUE(at::allclose(features, expected, 1e-4, 1e-5)) << "fuse " << fuse;
        }
        fs::remove_all(dir);
    }

    TEST(ModelFiles, RejectsAMismatchedBev)
    {
        const std::string dir = savedTinyModel("mismatch_bev");
        const TraversabilityModel model = TraversabilityModel::load(dir);
        EXPECT_THROW(model.features(at::rand({3, 300, 300})), InputError);
        EXPECT_THROW(model.features(at::rand({9, 37, 45})), InputError);
        EXPECT_NO_THROW(model.requireBev(37, 45, 0.2, InputChannels::Rgb));
        EXPECT_NE(errorOf([&] { model.requireBev(300, 300, 0.2, InputChannels::Rgb); }).find("37 x 45"), std::string::npos);
        EXPECT_THROW(model.requireBev(37, 45, 0.1, InputChannels::Rgb), InputError);
        EXPECT_THROW(model.requireBev(37, 45, 0.2, InputChannels::RgbAndGeometry), InputError);
        fs::remove_all(dir);
    }

    TEST(ModelFiles, RejectsCorruptedTruncatedAndMissingFiles)
    {
        const std::string dir = savedTinyModel("corrupt");
        const std::string weights = (fs::path(dir) / kModelWeightsFile).string();
        const std::string yaml = (fs::path(dir) / kModelConfigFile).string();
        const std::string good_weights = readAll(weights), good_yaml = readAll(yaml);

        std::string flipped = good_weights;
        flipped[flipped.size() / 2] = static_cast<char>(flipped[flipped.size() / 2] ^ 0x5A);
        writeAll(weights, flipped);
        EXPECT_NE(errorOf([&] { loadNetwork(dir, c10::Device(c10::kCPU)); }).find("corrupted"), std::string::npos);

        writeAll(weights, good_weights.substr(0, good_weights.size() / 3));
        EXPECT_NE(errorOf([&] { loadNetwork(dir, c10::Device(c10::kCPU)); }).find("truncated"), std::string::npos);

        // A truncated file whose size and hash were (wrongly) recorded: LibTorch's reader fails, still InputError.
        const std::string cut = good_weights.substr(0, good_weights.size() / 2);
        writeAll(weights, cut);
        std::string yaml_text = good_yaml;
        const auto replaceValue = [&](const std::string &key, const std::string &value) {
            const auto at = yaml_text.find(key + ": ");
            const auto end = yaml_text.find('\n', at);
            yaml_text.replace(at, end - at, key + ": " + value);
        };
        replaceValue("weights_bytes", std::to_string(cut.size()));
        replaceValue("weights_fnv1a64", fnv1a64(weights));
        writeAll(yaml, yaml_text);
        EXPECT_NE(errorOf([&] { loadNetwork(dir, c10::Device(c10::kCPU)); }).find(weights), std::string::npos);

        writeAll(weights, good_weights);
        writeAll(yaml, "format: trav-model/1\nbackbone: resnet18\n");
        EXPECT_NE(errorOf([&] { readModelConfig(dir); }).find("missing field"), std::string::npos);
        writeAll(yaml, "format: [unclosed\n");
        EXPECT_NE(errorOf([&] { readModelConfig(dir); }).find("YAML syntax error"), std::string::npos);
        fs::remove(yaml);
        EXPECT_NE(errorOf([&] { readModelConfig(dir); }).find("missing"), std::string::npos);
        fs::remove_all(dir);
    }

    TEST(ModelFiles, RejectsWeightsOfAnotherNetwork)
    {
        const std::string dir = savedTinyModel("other_net");
        const std::string yaml = (fs::path(dir) / kModelConfigFile).string();
        std::string text = readAll(yaml);
        const auto at = text.find("feature_dim: 8");
        ASSERT_NE(at, std::string::npos);
        text.replace(at, 14, "feature_dim: 12");
        writeAll(yaml, text);
        const std::string message = errorOf([&] { loadNetwork(dir, c10::Device(c10::kCPU)); });
        EXPECT_NE(message.find("head.weight"), std::string::npos) << message;
        fs::remove_all(dir);
    }
}  // namespace trav::learning
