#include "SimTestSupport.h"

#include "trav/sim/Simulation.h"

#include <iostream>

namespace trav::sim::test
{
    namespace
    {
        /// What a top-down sensor sees in one BEV cell: the colour and the height above the ground of the
        /// first surface from above, and the truth.
        struct CellSample
        {
            Eigen::Vector3d colour;
            double height;
            bool traversable;
        };

        std::vector<CellSample> sampleBevCells(const World &world, unsigned seed)
        {
            std::vector<CellSample> samples;
            const std::vector<VehicleState> track = driveRoute(world, VehicleOptions{}, 60.0, seed);
            for (std::size_t k = 0; k < track.size(); k += 600)
            {
                const Eigen::Isometry3d &T = track[k].T_world_vehicle;
                for (int r = 0; r < 300; r += 3)
                    for (int c = 0; c < 300; c += 3)
                    {
                        const Eigen::Vector3d p =
                            T * Eigen::Vector3d((150 - r - 0.5) * 0.2, (150 - c - 0.5) * 0.2, 0.0);
                        const GroundTruth truth = world.groundTruthAt(p.x(), p.y());
                        if (truth == GroundTruth::Unknown)
                            continue;
                        const double ground = world.heightAt(p.x(), p.y());
                        RaycastOptions options;
                        options.seed = static_cast<std::uint64_t>(k * 100000 + r * 300 + c);
                        const auto hit = world.raycast({p.x(), p.y(), ground + 40.0}, {0.0, 0.0, -1.0}, 80.0, options);
                        if (hit)
                            samples.push_back({hit->colour.cast<double>(), hit->point.z() - ground,
                                               truth == GroundTruth::Traversable});
                    }
            }
            return samples;
        }

        /// AUROC of the nearest-class-mean colour classifier (means fitted on the samples themselves).
        double colourAuroc(const std::vector<CellSample> &samples)
        {
            Eigen::Vector3d mean[2] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
            double count[2] = {0.0, 0.0};
            for (const CellSample &s : samples)
            {
                mean[s.traversable ? 0 : 1] += s.colour;
                count[s.traversable ? 0 : 1] += 1.0;
            }
            mean[0] /= count[0];
            mean[1] /= count[1];
            std::vector<double> traversable;
            std::vector<double> non_traversable;
            for (const CellSample &s : samples)
            {
                const double score = (s.colour - mean[0]).squaredNorm() - (s.colour - mean[1]).squaredNorm();
                (s.traversable ? traversable : non_traversable).push_back(score);
            }
            return auroc(traversable, non_traversable);
        }

        /// AUROC of "higher above the ground = non-traversable".
        double heightAuroc(const std::vector<CellSample> &samples)
        {
            std::vector<double> traversable;
            std::vector<double> non_traversable;
            for (const CellSample &s : samples)
                (s.traversable ? traversable : non_traversable).push_back(s.height);
            return auroc(traversable, non_traversable);
        }
    }  // namespace

    class NotEasy : public ::testing::TestWithParam<Scenario>
    {
    };

    TEST_P(NotEasy, NeitherColourNorHeightAloneSeparatesTraversability)
    {
        const World world = makeWorld(GetParam(), 9);
        const std::vector<CellSample> samples = sampleBevCells(world, 9);
        std::size_t traversable = 0;
        for (const CellSample &s : samples)
            traversable += s.traversable;
        const double share = static_cast<double>(traversable) / static_cast<double>(samples.size());
        EXPECT_GT(share, 0.15);  // both classes are well represented
        EXPECT_LT(share, 0.85);
        const double colour = colourAuroc(samples);
        const double height = heightAuroc(samples);
        std::cout << toString(GetParam()) << ": " << samples.size() << " cells, traversable " << share
                  << ", colour-only AUROC " << colour << ", height-only AUROC " << height << "\n";
        RecordProperty("colour_auroc", std::to_string(colour));
        RecordProperty("height_auroc", std::to_string(height));
        EXPECT_LT(colour, 0.9);
        EXPECT_LT(height, 0.9);
        EXPECT_GT(colour, 0.1);  // and not separating with the sign flipped either
        EXPECT_GT(height, 0.1);
    }

    INSTANTIATE_TEST_SUITE_P(Scenarios, NotEasy, ::testing::ValuesIn(kAllScenarios), scenarioName);
}  // namespace trav::sim::test
