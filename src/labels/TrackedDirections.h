#pragma once
/// \file
/// \brief Private to trav::labels (ObstacleDetector.cpp): a conservative test of which sensor rays can pass a
/// set of voxels, so the free-space ray casting walks only those rays.

#include <octomap/OcTree.h>

#include <vector>

namespace trav::labels::detail
{
    /// \brief Which rays from the sensor can pass a tracked voxel.
    ///
    /// Directions from the sensor are binned by azimuth and elevation; a bin keeps the least distance [m] from
    /// the sensor to a tracked voxel whose directions overlap it. A ray that ends nearer than its bin's distance
    /// passes no tracked voxel, so it need not be walked (most rays: those to the ground nearby, below the
    /// obstacles' elevations). Conservative: each voxel is widened to its circumscribed sphere plus a tenth of
    /// a voxel (octomap walks rays in float); the directions that hit the sphere lie within asin(radius /
    /// distance) of its centre's elevation and within asin(radius / horizontal distance) of its azimuth; one
    /// more bin on each side is marked. So mayPass() is true for every ray whose octomap walk
    /// (`computeRayKeys`) meets a tracked voxel (tests/labels/TrackedDirectionsTest.cpp).
    class TrackedDirections
    {
    public:
        /// \param tracked the voxels of interest \param origin the sensor, in the tree's frame [m]
        TrackedDirections(const octomap::KeySet &tracked, const octomap::OcTree &tree, const octomap::point3d &origin);

        /// \brief Whether the ray from the sensor to `end` [m] may pass a tracked voxel.
        bool mayPass(const octomap::point3d &end) const;

        static constexpr int kAzimuthBins = 1024;   ///< 0.35 deg each
        static constexpr int kElevationBins = 180;  ///< 1 deg each over [-90, 90] deg

    private:
        void mark(int first_azimuth, int azimuth_span, int low_elevation, int high_elevation, float reach);

        octomap::point3d origin_;
        std::vector<float> nearest_;  ///< [azimuth bin][elevation bin]: least distance to a tracked voxel [m]
    };
}  // namespace trav::labels::detail
