// The targets on the simulator's off-road drives (built only with TRAV_BUILD_SIMULATOR): traversable
// labels >= 0.99 precise and obstacle labels >= 0.97 precise against the simulator's ground truth.
#include "trav/labels/LabelGenerator.h"
#include "trav/labels/LabelPrecision.h"
#include "trav/sim/Simulation.h"

#include <gtest/gtest.h>

#include <iostream>

namespace trav::labels
{
    namespace
    {
        /// Labels `frames` sweeps (10 Hz) of the route of `scenario` / `seed` and scores them against
        /// groundTruthBev() of the true poses.
        LabelScores labelSimulatedFrames(sim::Scenario scenario, unsigned seed, int frames)
        {
            const sim::World world = sim::makeWorld(scenario, seed);
            const sim::VehicleOptions vehicle;
            const sim::LidarOptions lidar;
            constexpr double kStart = 1.5;  // [s]: past poses for the wheel tracks
            std::vector<double> stamps;
            std::vector<Eigen::Isometry3d> poses;
            for (const sim::VehicleState &state : sim::driveRoute(world, vehicle, kStart + 0.1 * frames + 3.0, seed))
            {
                stamps.push_back(static_cast<double>(state.stamp_ns) * 1e-9);
                poses.push_back(state.T_world_vehicle);
            }
            const drive::PoseTrack track(stamps, poses);
            LabelGenerator generator(vehicle.driveGeometry(), track, lidar.T_vehicle_lidar);
            LabelScores total;
            for (int frame = 0; frame < frames; ++frame)
            {
                const double stamp = kStart + 0.1 * frame;
                const Eigen::Isometry3d T_world_vehicle = *track.poseAt(stamp);
                const drive::PointCloud cloud =
                    sim::simulateSweep(world, T_world_vehicle * lidar.T_vehicle_lidar, lidar, 1000u * seed + frame)
                        .finitePoints();
                const FrameLabels labels = generator.labelFrame(
                    stamp, pointsInVehicleFrame(cloud.xyz, lidar.T_vehicle_lidar), LabelGrid().makeImage(255));
                total += scoreLabels(labels.labels, sim::groundTruthBev(world, T_world_vehicle));
            }
            std::cout << sim::toString(scenario) << " seed " << seed << ", " << frames << " frames: " << total.summary()
                      << "\n";
            return total;
        }

        TEST(SimulatedDrives, OffroadLabelsMeetThePrecisionTargets)
        {
            for (const sim::Scenario scenario : {sim::Scenario::OffroadSummer, sim::Scenario::OffroadWinter})
            {
                const LabelScores scores = labelSimulatedFrames(scenario, 1, 8);
                EXPECT_GE(scores.traversable.labelled, 1000u) << sim::toString(scenario);
                EXPECT_GE(scores.non_traversable.labelled, 200u) << sim::toString(scenario);
                EXPECT_GE(scores.traversable.precision(), 0.99) << sim::toString(scenario);
                EXPECT_GE(scores.non_traversable.precision(), 0.97) << sim::toString(scenario);
            }
        }
    }  // namespace
}  // namespace trav::labels
