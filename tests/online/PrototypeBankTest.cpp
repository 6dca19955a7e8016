// The CRP prototype queue of section III-D, rule by rule: opening, momentum updates, capacity and merging,
// fixed mode, similarity, files.
#include "trav/core/Error.h"
#include "trav/online/PrototypeBank.h"

#include "SimilarityKernel.h"  // private: both paths of PrototypeBank::similarity
#include "TempDir.h"

#include <ATen/ATen.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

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

        /// The CRP of section III-D written plainly (brute-force closest pair), to check the bank's cache.
        struct ReferenceBank
        {
            double alpha, m;
            std::size_t capacity;
            std::vector<std::vector<double>> v;
            std::vector<std::int64_t> counts;

            static void normalise(std::vector<double> &x)
            {
                double n = 0;
                for (double e : x)
                    n += e * e;
                for (double &e : x)
                    e /= std::sqrt(n);
            }
            static double dot(const std::vector<double> &a, const std::vector<double> &b)
            {
                double d = 0;
                for (std::size_t i = 0; i < a.size(); ++i)
                    d += a[i] * b[i];
                return d;
            }
            void observe(std::vector<double> z)
            {
                normalise(z);
                std::size_t best = 0;
                double s = -2;
                for (std::size_t k = 0; k < v.size(); ++k)
                    if (dot(z, v[k]) > s)
                        s = dot(z, v[best = k]);
                if (v.empty() || s < alpha)
                {
                    if (v.size() == capacity)
                    {
                        std::size_t a = 0, b = 1;
                        double closest = -2;
                        for (std::size_t i = 0; i < v.size(); ++i)
                            for (std::size_t j = i + 1; j < v.size(); ++j)
                                if (dot(v[i], v[j]) > closest)
                                {
                                    closest = dot(v[i], v[j]);
                                    a = i;
                                    b = j;
                                }
                        for (std::size_t d = 0; d < z.size(); ++d)
                            v[a][d] = (counts[a] * v[a][d] + counts[b] * v[b][d]) / double(counts[a] + counts[b]);
                        normalise(v[a]);
                        counts[a] += counts[b];
                        v.erase(v.begin() + b);
                        counts.erase(counts.begin() + b);
                    }
                    v.push_back(z);
                    counts.push_back(1);
                    return;
                }
                for (std::size_t d = 0; d < z.size(); ++d)
                    v[best][d] = m * v[best][d] + (1 - m) * z[d];
                normalise(v[best]);
                ++counts[best];
            }
        };

        TEST(PrototypeBank, MatchesAPlainImplementationOnARandomStream)
        {
            PrototypeBankOptions options;
            options.capacity = 6;
            options.new_prototype_similarity = 0.8;
            options.momentum = 0.9;
            PrototypeBank bank(3, options);
            ReferenceBank reference{0.8, 0.9, 6, {}, {}};
            at::manual_seed(7);
            const at::Tensor samples = at::randn({400, 3});
            for (std::int64_t n = 0; n < samples.size(0); ++n)
            {
                bank.observe(samples.narrow(0, n, 1));
                reference.observe({samples[n][0].item<double>(), samples[n][1].item<double>(), samples[n][2].item<double>()});
            }
            ASSERT_EQ(bank.size(), reference.v.size());
            EXPECT_EQ(bank.counts(), reference.counts);
            const at::Tensor prototypes = bank.prototypes();
            for (std::size_t k = 0; k < bank.size(); ++k)
                for (int d = 0; d < 3; ++d)
                    EXPECT_NEAR(prototypes[k][d].item<double>(), reference.v[k][d], 1e-4) << k << " " << d;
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

        TEST(PrototypeBank, ACandidateCountsInTheSimilarityOnlyOnceItHasMinSupportSamples)
        {
            PrototypeBankOptions options;
            options.min_support = 3;
            PrototypeBank bank(2, options);
            bank.observe(at::cat({planar(0.0), planar(0.0)}));
            EXPECT_EQ(bank.size(), 1u);
            EXPECT_FALSE(bank.hasSupportedPrototype());  // 2 of 3 samples: the bank knows nothing yet
            try
            {
                bank.similarity(planar(0.0));
                ADD_FAILURE() << "a bank of candidates answered";
            }
            catch (const InputError &e)
            {
                EXPECT_NE(std::string(e.what()).find("min_support"), std::string::npos) << e.what();
            }
            bank.observe(planar(0.0));
            EXPECT_EQ(bank.supportedCount(), 1u);
            bank.observe(at::cat({planar(M_PI), planar(M_PI)}));  // an odd pair opens a candidate, counted 2
            ASSERT_EQ(bank.size(), 2u);
            EXPECT_EQ(bank.supportedCount(), 1u);
            EXPECT_NEAR(bank.similarity(planar(M_PI))[0].item<float>(), -1.0, 1e-6);  // only (1, 0) speaks
            bank.observe(planar(M_PI));
            EXPECT_EQ(bank.supportedCount(), 2u);
            EXPECT_NEAR(bank.similarity(planar(M_PI))[0].item<float>(), 1.0, 1e-6);
        }

        TEST(PrototypeBank, GivenAndFixedPrototypesCountAtOnceAndSavedCountsAreKept)
        {
            PrototypeBankOptions options;
            options.min_support = 50;
            const PrototypeBank given(at::cat({planar(0.0), planar(1.5)}), options);
            EXPECT_EQ(given.supportedCount(), 2u);
            EXPECT_EQ(given.counts(), (std::vector<std::int64_t>{50, 50}));
            const PrototypeBank weighed(at::cat({planar(0.0), planar(1.5)}), {80, 3}, options);
            EXPECT_EQ(weighed.supportedCount(), 1u);
            EXPECT_NEAR(weighed.similarity(planar(1.5))[0].item<float>(), std::cos(1.5), 1e-6);
            options.mode = PrototypeMode::Fixed;
            EXPECT_EQ(PrototypeBank(at::cat({planar(0.0), planar(1.5)}), {80, 3}, options).supportedCount(), 2u);
            EXPECT_THROW(PrototypeBank(planar(0.0), {0}, options), InputError);
            EXPECT_THROW(PrototypeBank(planar(0.0), {1, 1}, options), InputError);
            PrototypeBankOptions bad;
            bad.min_support = 0;
            EXPECT_NE(bad.validate().find("min_support"), std::string::npos);

            const test::TempDir dir;
            weighed.save(dir.file("bank.json"));
            const PrototypeBank loaded = PrototypeBank::load(dir.file("bank.json"));
            EXPECT_EQ(loaded.options().min_support, 50);
            EXPECT_EQ(loaded.counts(), weighed.counts());
            EXPECT_EQ(loaded.supportedCount(), 1u);
        }

        /// max_k cos(f, v_k) in double precision, by definition (NaN for a non-finite feature, 0 for a zero one).
        std::vector<double> plainSimilarity(const at::Tensor &features, const at::Tensor &prototypes)
        {
            const at::Tensor f = features.to(at::kDouble).contiguous(), v = prototypes.to(at::kDouble).contiguous();
            std::vector<double> best(static_cast<std::size_t>(f.size(0)));
            for (std::int64_t n = 0; n < f.size(0); ++n)
            {
                double norm = 0.0;
                for (std::int64_t d = 0; d < f.size(1); ++d)
                    norm += f[n][d].item<double>() * f[n][d].item<double>();
                norm = std::sqrt(norm);
                double value = -std::numeric_limits<double>::infinity();
                for (std::int64_t k = 0; k < v.size(0); ++k)
                {
                    double dot = 0.0;
                    for (std::int64_t d = 0; d < f.size(1); ++d)
                        dot += f[n][d].item<double>() * v[k][d].item<double>();
                    value = std::max(value, dot);
                }
                best[static_cast<std::size_t>(n)] = !std::isfinite(norm) ? std::nan("") : value / std::max(norm, 1e-12);
            }
            return best;
        }

        TEST(PrototypeBank, SimilarityMatchesThePlainDefinitionInEveryLayout)
        {
            at::manual_seed(5);
            const float nan = std::nanf(""), inf = std::numeric_limits<float>::infinity();
            // Sizes that leave partial pixel blocks (16) and prototype tiles (5) of the CPU kernel.
            for (const auto &[pixels, dimension, prototypes] :
                 std::vector<std::tuple<std::int64_t, std::int64_t, std::int64_t>>{{203, 16, 37}, {50, 3, 1}, {17, 32, 5}})
            {
                PrototypeBankOptions options;
                options.capacity = static_cast<int>(prototypes);
                const PrototypeBank bank(at::randn({prototypes, dimension}), options);
                at::Tensor map = at::randn({dimension, pixels});  // a network's [D, N] output
                map.select(1, 2).zero_();
                map[0][4] = nan;
                map[dimension - 1][9] = inf;
                const at::Tensor row_major = map.t().contiguous();
                const std::vector<double> expected = plainSimilarity(row_major, bank.prototypes());
                const std::vector<std::pair<std::string, at::Tensor>> layouts{
                    {"row-major [N, D]", row_major},
                    {"[D, N] viewed as [N, D]", map.t()},
                    {"double", row_major.to(at::kDouble)},
                };
                for (const auto &[layout, features] : layouts)
                    // The bank's choice (the vector kernel on an AVX2 CPU) and the matrix-product path of other
                    // devices and CPUs.
                    for (const auto &[path, s] :
                         {std::pair{"bank", bank.similarity(features)},
                          std::pair{"matrix product", detail::similarityByMatrixProduct(features, bank.prototypes())}})
                    {
                        const std::string name = layout + ", " + path;
                        const at::Tensor values = s.to(at::kDouble).contiguous();
                        ASSERT_EQ(values.size(0), pixels) << name;
                        for (std::int64_t n = 0; n < pixels; ++n)
                        {
                            const double value = values[n].item<double>(), want = expected[static_cast<std::size_t>(n)];
                            if (std::isnan(want))
                                EXPECT_TRUE(std::isnan(value)) << name << " pixel " << n << ": " << value;
                            else
                                EXPECT_NEAR(value, want, 1e-5) << name << " pixel " << n << " (D " << dimension << ")";
                        }
                    }
                // Every other pixel: a view with a pixel stride of 2 D.
                const at::Tensor strided = bank.similarity(row_major.slice(0, 0, pixels, 2)).contiguous();
                for (std::int64_t n = 0; 2 * n < pixels; ++n)
                {
                    const double want = expected[static_cast<std::size_t>(2 * n)];
                    if (std::isnan(want))
                        continue;
                    EXPECT_NEAR(strided[n].item<double>(), want, 1e-5) << n;
                }
                EXPECT_EQ(bank.similarity(at::zeros({0, dimension})).size(0), 0);
            }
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
            // Numbers beyond their field's type: a libFuzzer finding (tests/fuzz, prototypes_json) converted
            // 5.3e19 into a long, undefined behaviour; now each is an error naming the field.
            const std::string head = R"({"format": "trav-prototypes/1", "dimension": 2, "options": {"capacity": 10, )"
                                     R"("mode": "adaptive", "momentum": 0.99, "new_prototype_similarity": 0.9, )";
            std::ofstream(dir.file("support.json"))
                << head << R"("min_support": 53330000000002178080}, "counts": [1], "prototypes": [[1, 0]]})";
            std::ofstream(dir.file("value.json"))
                << head << R"("min_support": 1}, "counts": [1], "prototypes": [[1e40, 0]]})";
            std::ofstream(dir.file("count.json"))
                << head << R"("min_support": 1}, "counts": [2.5], "prototypes": [[1, 0]]})";
            std::ofstream(dir.file("dimension.json"))
                << R"({"format": "trav-prototypes/1", "dimension": 1e12, "options": {}, "counts": [], "prototypes": []})";
            const std::pair<const char *, const char *> cases[] = {{"broken.json", ""},
                                                                   {"missing.json", ""},
                                                                   {"support.json", "options.min_support"},
                                                                   {"value.json", "prototypes[0][0]"},
                                                                   {"count.json", "counts[0]"},
                                                                   {"dimension.json", "dimension"}};
            for (const auto &[name, field] : cases)
            {
                try
                {
                    PrototypeBank::load(dir.file(name));
                    ADD_FAILURE() << name << " loaded";
                }
                catch (const InputError &e)
                {
                    EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
                    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
                }
            }
        }
    }  // namespace
}  // namespace trav::online
