// Similarity -> T: the linear rule, the logistic rule and its fit on labelled similarities (hand-derived
// optimum for two equal-variance Gaussians), class balance, the file, and the model folder's pair of files.
#include "trav/core/Error.h"
#include "trav/online/SimilarityMapping.h"
#include "trav/online/TrainingPrototypes.h"

#include "TempDir.h"

#include <ATen/ATen.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <vector>

namespace trav::online
{
    namespace
    {
        std::vector<float> gaussian(double mean, double sigma, std::size_t count, unsigned seed)
        {
            std::mt19937 random(seed);
            std::normal_distribution<double> normal(mean, sigma);
            std::vector<float> values(count);
            for (float &v : values)
                v = static_cast<float>(normal(random));
            return values;
        }

        void expectMonotoneInUnitRange(const SimilarityMapping &mapping)
        {
            float previous = -1.0F;
            for (float s = -1.0F; s <= 1.0F; s += 0.001F)
            {
                const float t = mapping(s);
                EXPECT_GE(t, previous) << s;
                EXPECT_GE(t, 0.0F);
                EXPECT_LE(t, 1.0F);
                previous = t;
            }
        }

        void writeText(const std::string &path, const std::string &text)
        {
            std::ofstream(path) << text;
        }
    }  // namespace

    TEST(SimilarityMapping, LinearIsMonotoneAndClamped)
    {
        SimilarityMapping mapping;  // the default: the cosine's whole range, (s + 1) / 2
        EXPECT_FLOAT_EQ(mapping(-1.0F), 0.0F);
        EXPECT_FLOAT_EQ(mapping(-0.5F), 0.25F);
        EXPECT_FLOAT_EQ(mapping(0.0F), 0.5F);
        EXPECT_FLOAT_EQ(mapping(1.0F), 1.0F);
        expectMonotoneInUnitRange(mapping);
        mapping.zero_at = 0.0;  // clamped below 0
        EXPECT_FLOAT_EQ(mapping(-0.5F), 0.0F);
        EXPECT_FLOAT_EQ(mapping(0.25F), 0.25F);
        mapping.zero_at = 0.5;
        EXPECT_FLOAT_EQ(mapping(0.75F), 0.5F);
        expectMonotoneInUnitRange(mapping);
    }

    TEST(SimilarityMapping, LogisticIsHalfAtItsCentreAndMonotone)
    {
        SimilarityMapping mapping;
        mapping.kind = SimilarityMapping::Kind::Logistic;
        mapping.centre = 0.8;
        mapping.width = 0.02;
        EXPECT_FLOAT_EQ(mapping(0.8F), 0.5F);
        EXPECT_NEAR(mapping(0.82F), 1.0 / (1.0 + std::exp(-1.0)), 1e-6);
        EXPECT_NEAR(mapping(0.78F), 1.0 / (1.0 + std::exp(1.0)), 1e-6);
        EXPECT_TRUE(std::isnan(mapping(std::nanf(""))));
        expectMonotoneInUnitRange(mapping);
        // It does not saturate where the clamped cosine does: distinct similarities above 0.9 keep distinct codes.
        EXPECT_LT(std::lround(254.0 * mapping(0.80F)), std::lround(254.0 * mapping(0.81F)));
        mapping.width = 0.0;
        EXPECT_NE(mapping.validate().find("mapping.width"), std::string::npos);
        mapping.width = 0.02;
        mapping.centre = 1.5;
        EXPECT_NE(mapping.validate().find("mapping.centre"), std::string::npos);
    }

    // Two Gaussians of equal variance sigma^2 and equal weight: the log-odds are exactly linear in s,
    // (mu1 - mu0) / sigma^2 (s - (mu0 + mu1) / 2), so the optimum is centre = (mu0 + mu1) / 2 and
    // width = sigma^2 / (mu1 - mu0): 0.8 and 0.032 here (classes 2.5 sigma apart: they overlap, as real ones do).
    TEST(SimilarityMapping, FitRecoversTheLogOddsOfTwoGaussians)
    {
        const std::vector<float> traversable = gaussian(0.9, 0.08, 40000, 1);
        const std::vector<float> non_traversable = gaussian(0.7, 0.08, 40000, 2);
        const SimilarityMappingFit fit = fitLogisticMapping(traversable, non_traversable);
        EXPECT_EQ(fit.mapping.kind, SimilarityMapping::Kind::Logistic);
        EXPECT_NEAR(fit.mapping.centre, 0.8, 0.003);
        EXPECT_NEAR(fit.mapping.width, 0.032, 0.032 * 0.05);
        EXPECT_EQ(fit.traversable, 40000u);
        EXPECT_EQ(fit.non_traversable, 40000u);
        EXPECT_GT(fit.mean_traversable, 0.75);
        EXPECT_LT(fit.mean_non_traversable, 0.25);
        EXPECT_TRUE(fit.mapping.validate().empty()) << fit.mapping.validate();
    }

    // Each class weighs one half whatever its count: repeating every negative ten times changes nothing; NaN
    // values are left out.
    TEST(SimilarityMapping, FitWeighsTheClassesEquallyAndSkipsNaN)
    {
        const std::vector<float> traversable = gaussian(0.85, 0.05, 3000, 3);
        const std::vector<float> non_traversable = gaussian(0.6, 0.08, 500, 4);
        std::vector<float> repeated;
        for (int copy = 0; copy < 10; ++copy)
            repeated.insert(repeated.end(), non_traversable.begin(), non_traversable.end());
        repeated.push_back(std::nanf(""));
        const SimilarityMappingFit once = fitLogisticMapping(traversable, non_traversable);
        const SimilarityMappingFit ten_times = fitLogisticMapping(traversable, repeated);
        EXPECT_NEAR(once.mapping.centre, ten_times.mapping.centre, 1e-6);
        EXPECT_NEAR(once.mapping.width, ten_times.mapping.width, 1e-6);
        EXPECT_EQ(ten_times.non_traversable, 5000u);
    }

    TEST(SimilarityMapping, FitRefusesWhatNoIncreasingMappingSeparates)
    {
        EXPECT_THROW(fitLogisticMapping({}, {0.5F}), InputError);
        EXPECT_THROW(fitLogisticMapping({std::nanf("")}, {0.5F}), InputError);
        try
        {
            fitLogisticMapping(gaussian(0.5, 0.05, 100, 5), gaussian(0.8, 0.05, 100, 6));
            FAIL() << "no InputError";
        }
        catch (const InputError &e)
        {
            EXPECT_NE(std::string(e.what()).find("not more similar"), std::string::npos) << e.what();
        }
        // Perfectly separated classes stay finite (the ridge) and within the valid width.
        const SimilarityMappingFit separated = fitLogisticMapping({0.9F, 0.95F}, {0.1F, 0.2F});
        EXPECT_TRUE(separated.mapping.validate().empty()) << separated.mapping.validate();
        EXPECT_GT(separated.mapping.centre, 0.2);
        EXPECT_LT(separated.mapping.centre, 0.9);
    }

    TEST(SimilarityMapping, FileRoundTripsAndErrorsNameTheFile)
    {
        const test::TempDir dir;
        const SimilarityMappingFit fit = fitLogisticMapping(gaussian(0.9, 0.03, 1000, 7), gaussian(0.7, 0.03, 1000, 8));
        saveSimilarityMapping(fit, dir.file("m.json"));
        const SimilarityMapping loaded = loadSimilarityMapping(dir.file("m.json"));
        EXPECT_EQ(loaded.kind, SimilarityMapping::Kind::Logistic);
        EXPECT_DOUBLE_EQ(loaded.centre, fit.mapping.centre);
        EXPECT_DOUBLE_EQ(loaded.width, fit.mapping.width);

        const auto expectError = [&](const std::string &text, const std::string &needle) {
            writeText(dir.file("bad.json"), text);
            try
            {
                loadSimilarityMapping(dir.file("bad.json"));
                ADD_FAILURE() << "no InputError for " << text;
            }
            catch (const InputError &e)
            {
                const std::string message = e.what();
                EXPECT_NE(message.find("bad.json"), std::string::npos) << message;
                EXPECT_NE(message.find(needle), std::string::npos) << message;
            }
        };
        expectError("{", "malformed");
        expectError(R"({"format": "other"})", "format");
        expectError(R"({"format": "trav-similarity-mapping/1", "kind": "cubic"})", "cubic");
        expectError(R"({"format": "trav-similarity-mapping/1", "kind": "logistic", "centre": 0.8})", "malformed");
        expectError(R"({"format": "trav-similarity-mapping/1", "kind": "logistic", "centre": 0.8, "width": -1})",
                    "mapping.width");
        EXPECT_THROW(loadSimilarityMapping(dir.file("missing.json")), InputError);
    }

    // A model folder never pairs a new bank with an old mapping: saving without a fitted mapping removes it.
    TEST(SimilarityMapping, SavingTheTrainingSetWithoutAMappingRemovesAnOldOne)
    {
        const test::TempDir dir;
        PrototypeBankOptions fixed;
        fixed.mode = PrototypeMode::Fixed;
        TrainingSetPrototypes prototypes{PrototypeBank(at::eye(4).slice(0, 0, 2), fixed), std::nullopt, {}};
        prototypes.mapping = fitLogisticMapping(gaussian(0.9, 0.03, 100, 9), gaussian(0.7, 0.03, 100, 10));
        saveTrainingSetPrototypes(prototypes, dir.str());
        EXPECT_TRUE(std::filesystem::exists(dir.file("prototypes.json")));
        EXPECT_TRUE(std::filesystem::exists(dir.file(kSimilarityMappingFile)));
        prototypes.mapping.reset();
        saveTrainingSetPrototypes(prototypes, dir.str());
        EXPECT_TRUE(std::filesystem::exists(dir.file("prototypes.json")));
        EXPECT_FALSE(std::filesystem::exists(dir.file(kSimilarityMappingFile)));
        EXPECT_EQ(PrototypeBank::load(dir.file("prototypes.json")).size(), 2u);
    }
}  // namespace trav::online
