// The losses of section III-C (eq. 5-12) against hand-computed values and finite-difference gradients.
#include "trav/learning/ContrastiveLosses.h"

#include <ATen/ATen.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

namespace trav::learning
{
    namespace
    {
        at::Tensor rows(std::initializer_list<std::initializer_list<double>> values)
        {
            std::vector<double> flat;
            int64_t n = 0, d = 0;
            for (const auto &row : values)
            {
                d = static_cast<int64_t>(row.size());
                flat.insert(flat.end(), row.begin(), row.end());
                ++n;
            }
            return at::tensor(flat, at::kDouble).view({n, d});
        }

        double value(const at::Tensor &t)
        {
            return t.item<double>();
        }

        /// Max |autograd - central difference| of loss(x) with respect to x (double precision).
        double gradientError(const at::Tensor &x0, const std::function<at::Tensor(const at::Tensor &)> &loss)
        {
            at::Tensor x = x0.clone().set_requires_grad(true);
            loss(x).backward();
            const at::Tensor analytic = x.grad().clone();
            const double h = 1e-6;
            double worst = 0.0;
            at::Tensor probe = x0.clone();
            auto *p = probe.data_ptr<double>();
            for (int64_t i = 0; i < probe.numel(); ++i)
            {
                const double keep = p[i];
                p[i] = keep + h;
                const double up = value(loss(probe));
                p[i] = keep - h;
                const double down = value(loss(probe));
                p[i] = keep;
                worst = std::max(worst, std::abs((up - down) / (2 * h) - analytic.view(-1)[i].item<double>()));
            }
            return worst;
        }

        at::Tensor unitRows(int64_t n, int64_t d, uint64_t seed)
        {
            at::Generator g = at::detail::createCPUGenerator(seed);
            at::Tensor x = at::randn({n, d}, g, at::TensorOptions().dtype(at::kDouble));
            return x / x.norm(2, {1}, true);
        }
    }  // namespace

    TEST(ContrastLoss, MatchesEquation5ByHand)
    {
        // N = 2, one negative, tau = 1. i = 0: log(e^0 / e^-1) = 1; i = 1: log(e^0 / e^0) = 0.
        // L = -(1 + 0) / (2 * 1) = -0.5.
        EXPECT_NEAR(value(contrastLoss(rows({{1, 0}, {0, 1}}), rows({{-1, 0}}), 1.0)), -0.5, 1e-12);
        // tau = 0.5, two negatives. i = 0 (z0 = (1,0)): z0.z1 = 0.6, negatives 0, -1:
        //   log(e^1.2 / (e^0 + e^-2)) = 1.2 - ln(1 + e^-2);
        // i = 1 (z1 = (0.6,0.8)): z1.z0 = 0.6, negatives 0.8, -0.6: 1.2 - ln(e^1.6 + e^-1.2).
        const double expected = -((1.2 - std::log(1 + std::exp(-2.0))) + (1.2 - std::log(std::exp(1.6) + std::exp(-1.2)))) / 2.0;
        EXPECT_NEAR(value(contrastLoss(rows({{1, 0}, {0.6, 0.8}}), rows({{0, 1}, {-1, 0}}), 0.5)), expected, 1e-12);
        EXPECT_NEAR(expected, -0.307020, 1e-6);
    }

    TEST(ContrastLoss, IsZeroButAttachedWithoutPairsOrNegatives)
    {
        at::Tensor one = rows({{1, 0}}).set_requires_grad(true);
        at::Tensor loss = contrastLoss(one, rows({{0, 1}}), 0.05);
        EXPECT_EQ(value(loss), 0.0);
        loss.backward();
        EXPECT_TRUE(one.grad().defined());
        EXPECT_EQ(value(contrastLoss(rows({{1, 0}, {0, 1}}), at::zeros({0, 2}, at::kDouble), 0.05)), 0.0);
    }

    TEST(ProtoLoss, MatchesEquation7ByHand)
    {
        // One sample, tau = 1. Level 1: positive (1,0), negative (0,1): ln(e^1 + e^0) - 1 = ln(1 + e^-1).
        // Level 2: positive (0.6,0.8) -> 0.6; negatives (-1,0) -> -1, (0,-1) -> 0: ln(e^0.6 + e^-1 + e^0) - 0.6.
        const at::Tensor z = rows({{1, 0}});
        const double level1 = std::log(1 + std::exp(-1.0));
        const double level2 = std::log(std::exp(0.6) + std::exp(-1.0) + 1.0) - 0.6;
        EXPECT_NEAR(level1, 0.3132617, 1e-6);
        const at::Tensor loss = protoLoss(z, {rows({{1, 0}}), rows({{0.6, 0.8}})},
                                          {rows({{0, 1}}), rows({{-1, 0}, {0, -1}})}, 1.0);
        EXPECT_NEAR(value(loss), (level1 + level2) / 2.0, 1e-12);
        // tau scales the logits: tau = 0.5 on level 1 alone: ln(1 + e^-2).
        EXPECT_NEAR(value(protoLoss(z, {rows({{1, 0}})}, {rows({{0, 1}})}, 0.5)), std::log(1 + std::exp(-2.0)), 1e-12);
    }

    TEST(ClusterLoss, UsesOwnNearestPrototypeAndTheOtherClassAsNegatives)
    {
        // Eq. 8 with r larger than the other class's prototypes (all taken): each sample's positive is its
        // nearest own prototype.
        const at::Tensor trav = rows({{1, 0}});
        const at::Tensor untrav = rows({{0, 1}});
        const std::vector<at::Tensor> p_trav = {rows({{0.6, 0.8}, {1, 0}})};
        const std::vector<at::Tensor> p_untrav = {rows({{-1, 0}})};
        at::Generator g = at::detail::createCPUGenerator(1);
        const double trav_term = std::log(std::exp(1.0) + std::exp(-1.0)) - 1.0;        // pos (1,0), neg (-1,0)
        // untrav (0,1): positive (-1,0) -> 0; negatives (0.6,0.8) -> 0.8 and (1,0) -> 0.
        const double untrav_full = std::log(std::exp(0.0) + std::exp(0.8) + std::exp(0.0)) - 0.0;
        EXPECT_NEAR(value(clusterLoss(trav, untrav, p_trav, p_untrav, 5, 1.0, g)), trav_term + untrav_full, 1e-12);
    }

    TEST(UnlabelLoss, AssignsTheMostSimilarPrototypeOfEitherClass)
    {
        // Eq. 9: cosine similarity, so the prototypes' norms do not matter.
        const at::Tensor z = rows({{1, 0.1}, {-0.2, 1}});
        const auto assigned = assignUnlabelled(z, {rows({{2, 0}, {0, -1}})}, {rows({{0, 3}})});
        ASSERT_EQ(assigned.size(), 1u);
        EXPECT_TRUE(at::allclose(assigned[0], rows({{2, 0}, {0, 3}})));
    }

    TEST(PsaLoss, MatchesEquations10And11ByHand)
    {
        // v = (1, 0) + 0.1 (1, 1) = (1.1, 0.1); ||v - (0, 1)||^2 = 1.21 + 0.81 = 2.02. Second level (1, 0):
        // 0.01 + 0.01 = 0.02. Mean over M = 2: 1.02.
        const at::Tensor loss = psaLoss(rows({{1, 0}}), {rows({{0, 1}}), rows({{1, 0}})}, rows({{1, 1}}), 0.1);
        EXPECT_NEAR(value(loss), 1.02, 1e-12);
        // With sigma = 0 it is the mean squared distance to the assigned prototypes.
        EXPECT_NEAR(value(psaLoss(rows({{1, 0}, {0, 1}}), {rows({{0, 1}, {0, 1}})}, rows({{5, 5}, {5, 5}}), 0.0)), 1.0, 1e-12);
    }

    TEST(LossWeight, FollowsMinOneEpochOverE)
    {
        EXPECT_EQ(lossWeight(0, 60), 0.0);
        EXPECT_DOUBLE_EQ(lossWeight(30, 60), 0.5);
        EXPECT_EQ(lossWeight(60, 60), 1.0);
        EXPECT_EQ(lossWeight(90, 60), 1.0);
        EXPECT_EQ(lossWeight(3, 0), 1.0);
    }

    TEST(LossGradients, AgreeWithFiniteDifferences)
    {
        const at::Tensor trav = unitRows(4, 3, 1);
        const at::Tensor untrav = unitRows(3, 3, 2);
        const double tau = 0.5;
        EXPECT_LT(gradientError(trav, [&](const at::Tensor &x) { return contrastLoss(x, untrav, tau); }), 1e-6);
        EXPECT_LT(gradientError(untrav, [&](const at::Tensor &x) { return contrastLoss(trav, x, tau); }), 1e-6);

        const std::vector<at::Tensor> positives = {unitRows(4, 3, 3), unitRows(4, 3, 4)};
        const std::vector<at::Tensor> negatives = {unitRows(2, 3, 5), unitRows(3, 3, 6)};
        EXPECT_LT(gradientError(trav, [&](const at::Tensor &x) { return protoLoss(x, positives, negatives, tau); }), 1e-6);

        const at::Tensor noise = unitRows(4, 3, 7);
        EXPECT_LT(gradientError(trav, [&](const at::Tensor &x) { return psaLoss(x, positives, noise, 0.3); }), 1e-6);

        // The sampled versions with fixed prototypes: the assignment is piecewise constant, the gradient of
        // each piece is the above.
        const std::vector<at::Tensor> p_trav = {unitRows(3, 3, 8)};
        const std::vector<at::Tensor> p_untrav = {unitRows(3, 3, 9)};
        EXPECT_LT(gradientError(trav, [&](const at::Tensor &x) {
                      at::Generator g = at::detail::createCPUGenerator(11);
                      return clusterLoss(x, untrav, p_trav, p_untrav, 2, tau, g);
                  }),
                  1e-6);
        EXPECT_LT(gradientError(trav, [&](const at::Tensor &x) {
                      at::Generator g = at::detail::createCPUGenerator(12);
                      return unlabelLoss(x, p_trav, p_untrav, 0.1, g);
                  }),
                  1e-6);
    }
}  // namespace trav::learning
