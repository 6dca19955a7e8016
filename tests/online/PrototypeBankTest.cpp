// The CRP prototype queue of section III-D, rule by rule: opening, momentum updates, capacity and merging,
// fixed mode, similarity, files.
#include "trav/core/Error.h"
#include "trav/online/PrototypeBank.h"

#include "TempDir.h"

#include <ATen/ATen.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

namespace trav::online
{
    namespace
    {
        /// A unit vector in the plane at angle `radians`, as a [1, 2] tensor.
        at::Tensor planar(double radians)
        {
            return at::tensor({static_cast<float>(std::cos(radians)), static_cast<float>(std::sin(radians))})
                .reshape({1, 2});
        }

        TEST(PrototypeBank, TheFirstSampleOpensTheFirstPrototypeNormalised)
        {
            PrototypeBank bank(2);
            const PrototypeUpdate update = bank.observe(at::tensor({3.0F, 4.0F}).reshape({1, 2}));
            EXPECT_EQ(update.opened, 1u);
            ASSERT_EQ(bank.size(), 1u);
            EXPECT_NEAR(bank.prototypes()[0][0].item<float>(), 0.6F, 1e-6);
            EXPECT_NEAR(bank.prototypes()[0][1].item<float>(), 0.8F, 1e-6);
        }

        TEST(PrototypeBank, JustBelowAlphaOpensJustAboveUpdates)
        {
            const double alpha = PrototypeBankOptions{}.new_prototype_similarity;  // 0.9
            PrototypeBank bank(2);
            bank.observe(planar(0.0));
            bank.observe(planar(std::acos(alpha - 1e-3)));  // cos = 0.899: a new prototype
            EXPECT_EQ(bank.size(), 2u);

            PrototypeBank other(2);
            other.observe(planar(0.0));
            const PrototypeUpdate update = other.observe(planar(std::acos(alpha + 1e-3)));  // cos = 0.901: update
            EXPECT_EQ(other.size(), 1u);
            EXPECT_EQ(update.updated, 1u);
            EXPECT_EQ(other.counts()[0], 2);
        }

        TEST(PrototypeBank, TheMomentumUpdateHasTheHandComputedValue)
        {
            PrototypeBank bank(2);
            bank.observe(planar(0.0));
            const double theta = std::acos(0.95);
            bank.observe(planar(theta));
            // v = normalise(0.99 (1, 0) + 0.01 (cos t, sin t)) = normalise(0.9995, 0.01 sin t)
            const double x = 0.99 + 0.01 * 0.95, y = 0.01 * std::sin(theta), norm = std::hypot(x, y);
            EXPECT_NEAR(bank.prototypes()[0][0].item<float>(), x / norm, 1e-6);
            EXPECT_NEAR(bank.prototypes()[0][1].item<float>(), y / norm, 1e-6);
        }

        TEST(PrototypeBank, AFullQueueMergesItsClosestPairAndKeepsItsSize)
        {
            PrototypeBankOptions options;
            options.capacity = 3;
            PrototypeBank bank(2, options);
            // 0 and 0.6 rad are the closest pair (cos 0.825 < alpha: both open a prototype).
            for (const double angle : {0.0, 0.6, 2.0, -2.0})
                bank.observe(planar(angle));
            ASSERT_EQ(bank.size(), 3u);
            EXPECT_EQ(bank.counts()[0], 2);  // the merged pair
            const at::Tensor merged = bank.prototypes()[0];
            EXPECT_NEAR(merged[0].item<float>(), std::cos(0.3), 1e-6);  // equal weights: the bisector
            EXPECT_NEAR(merged[1].item<float>(), std::sin(0.3), 1e-6);
            EXPECT_NEAR(bank.prototypes()[2][0].item<float>(), std::cos(-2.0), 1e-6);  // the newest
            for (int i = 0; i < 20; ++i)
                bank.observe(planar(0.5 * i));
            EXPECT_EQ(bank.size(), 3u);
        }

        TEST(PrototypeBank, FixedModeNeverChanges)
        {
            PrototypeBankOptions options;
            options.mode = PrototypeMode::Fixed;
            PrototypeBank bank(at::cat({planar(0.0), planar(1.5)}), options);
            const at::Tensor before = bank.prototypes();
            const PrototypeUpdate update = bank.observe(at::cat({planar(0.1), planar(3.0), planar(-1.0)}));
            EXPECT_EQ(update.opened + update.updated, 0u);
            EXPECT_TRUE(at::equal(before, bank.prototypes()));
            EXPECT_EQ(bank.size(), 2u);
        }

        TEST(PrototypeBank, SimilarityIsTheBestCosine)
        {
            PrototypeBank bank(at::cat({planar(0.0), planar(M_PI / 2)}), PrototypeBankOptions{});
            const at::Tensor features = at::cat({planar(0.3), planar(M_PI), at::tensor({0.0F, -2.0F}).reshape({1, 2})});
            const at::Tensor s = bank.similarity(features);
            ASSERT_EQ(s.size(0), 3);
            EXPECT_NEAR(s[0].item<float>(), std::cos(0.3), 1e-6);
            EXPECT_NEAR(s[1].item<float>(), 0.0, 1e-6);   // (-1, 0): cos 0 with (0, 1), -1 with (1, 0)
            EXPECT_NEAR(s[2].item<float>(), 0.0, 1e-6);   // (0, -1): 0 with (1, 0)
        }

        TEST(PrototypeBank, SkipsNonFiniteAndZeroSamplesAndRejectsWrongShapes)
        {
            PrototypeBank bank(2);
            const float nan = std::nanf("");
            const PrototypeUpdate update = bank.observe(at::tensor({nan, 1.0F, 0.0F, 0.0F, 1.0F, 0.0F}).reshape({3, 2}));
            EXPECT_EQ(update.skipped, 2u);
            EXPECT_EQ(update.samples, 1u);
            EXPECT_EQ(bank.size(), 1u);
            EXPECT_THROW(bank.observe(at::zeros({4, 3})), InputError);
            EXPECT_THROW(bank.similarity(at::zeros({4})), InputError);
            EXPECT_THROW(PrototypeBank(2).similarity(at::zeros({1, 2})), InputError);  // empty bank
            PrototypeBankOptions bad;
            bad.momentum = 1.0;
            EXPECT_THROW(PrototypeBank(2, bad), InputError);
            EXPECT_THROW(PrototypeBank(0), InputError);
            EXPECT_THROW(parsePrototypeMode("sometimes"), InputError);
        }

        TEST(PrototypeBank, SavesAndLoadsAndNamesTheFileOnErrors)
        {
            const test::TempDir dir;
            PrototypeBankOptions options;
            options.capacity = 7;
            PrototypeBank bank(2, options);
            for (const double angle : {0.0, 0.1, 1.5, 3.0})
                bank.observe(planar(angle));
            bank.save(dir.file("bank.json"));
            const PrototypeBank loaded = PrototypeBank::load(dir.file("bank.json"));
            EXPECT_TRUE(at::allclose(loaded.prototypes(), bank.prototypes()));
            EXPECT_EQ(loaded.counts(), bank.counts());
            EXPECT_EQ(loaded.options().capacity, 7);
            PrototypeBankOptions fixed;
            fixed.mode = PrototypeMode::Fixed;
            EXPECT_EQ(PrototypeBank::load(dir.file("bank.json"), fixed).options().mode, PrototypeMode::Fixed);

            std::ofstream(dir.file("broken.json")) << "{\"format\": \"trav-prototypes/1\", \"dimension\": 2, ";
            for (const std::string name : {"broken.json", "missing.json"})
            {
                try
                {
                    PrototypeBank::load(dir.file(name));
                    ADD_FAILURE() << name << " loaded";
                }
                catch (const InputError &e)
                {
                    EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
                }
            }
        }
    }  // namespace
}  // namespace trav::online
