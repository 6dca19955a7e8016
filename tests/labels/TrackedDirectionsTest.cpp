// The ray pruning of the obstacle detector's free-space update (src/labels/TrackedDirections.h): it may only skip
// rays whose octomap walk meets no tracked voxel. Checked against the walk itself on random scenes.
#include "TrackedDirections.h"

#include <gtest/gtest.h>

#include <random>

namespace trav::labels::detail
{
    namespace
    {
        TEST(TrackedDirections, NeverSkipsARayThatMeetsATrackedVoxel)
        {
            std::mt19937 random(7);
            std::uniform_real_distribution<float> horizontal(-30.0F, 30.0F), height(-1.0F, 3.0F);
            octomap::OcTree tree(0.2);
            std::size_t walked_and_met = 0, skipped = 0, rays = 0;
            for (int scene = 0; scene < 20; ++scene)
            {
                // Obstacles: a few hundred voxels, some next to the sensor, some straight above it.
                const octomap::point3d origin(horizontal(random) / 10.0F, horizontal(random) / 10.0F, 1.8F);
                octomap::KeySet tracked;
                for (int v = 0; v < 300; ++v)
                {
                    const float scale = v < 30 ? 0.1F : 1.0F;
                    tracked.insert(tree.coordToKey(origin + octomap::point3d(horizontal(random) * scale,
                                                                             horizontal(random) * scale, height(random) - 1.8F)));
                }
                tracked.insert(tree.coordToKey(origin + octomap::point3d(0.0F, 0.0F, 0.6F)));
                const TrackedDirections directions(tracked, tree, origin);
                octomap::KeyRay ray;
                for (int r = 0; r < 2000; ++r, ++rays)
                {
                    const octomap::point3d end = tree.keyToCoord(tree.coordToKey(
                        octomap::point3d(horizontal(random), horizontal(random), height(random) - 1.0F)));
                    ASSERT_TRUE(tree.computeRayKeys(origin, end, ray));
                    bool meets = false;
                    for (const octomap::OcTreeKey &key : ray)
                        meets = meets || tracked.count(key) > 0;
                    if (!directions.mayPass(end))
                    {
                        ++skipped;
                        EXPECT_FALSE(meets) << "scene " << scene << ": a skipped ray to (" << end.x() << ", " << end.y()
                                            << ", " << end.z() << ") meets a tracked voxel";
                    }
                    walked_and_met += meets ? 1 : 0;
                }
            }
            std::cout << rays << " rays: " << walked_and_met << " meet a tracked voxel, " << skipped << " skipped\n";
            EXPECT_GT(walked_and_met, 100u);  // the scenes are not trivially empty
            EXPECT_GT(skipped, rays / 4);     // and the pruning does prune
        }
    }  // namespace
}  // namespace trav::labels::detail
