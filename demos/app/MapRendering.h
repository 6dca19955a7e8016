#pragma once
/// \file
/// \brief Pictures of maps and paths for people (PNG via OpenCV).

#include "trav/core/TraversabilityMap.h"
#include "trav/curves/PlanarCurve.h"
#include "trav/plugin/VehicleFootprint.h"

#include <opencv2/core.hpp>

#include <string>
#include <vector>

namespace trav::app
{
    /// \brief A map drawn as an image, world +y up, with the mapping from world [m] to pixels.
    /// \brief Writes `image` (8-bit BGR or grey) as a PNG, atomically. \throws InputError naming the path.
    void writePngAtomically(const std::string &path, const cv::Mat &image);

    class MapCanvas
    {
    public:
        /// \brief Draws the map: traversability from red (p = 0) through yellow to green (p = 1), lethal
        /// cells black, unobserved cells grey; each cell `scale` pixels wide, chosen so that the image is
        /// at least `min_size_px` wide or high.
        explicit MapCanvas(const TraversabilityMap &map, int min_size_px = 600);

        cv::Point toPixel(double x, double y) const;
        /// \brief A polyline through the poses.
        void drawPath(const std::vector<curves::Pose2D> &poses, const cv::Scalar &colour, int thickness = 2);
        /// \brief Footprint outlines every `spacing` [m] along the poses (and at both ends).
        void drawFootprints(const std::vector<curves::Pose2D> &poses, const plugin::VehicleFootprint &footprint,
                            double spacing, const cv::Scalar &colour);
        /// \brief A marked pose: a disc and an arrow along its heading.
        void drawPose(const curves::Pose2D &pose, const cv::Scalar &colour, const std::string &label);
        void drawLegend(const std::vector<std::pair<std::string, cv::Scalar>> &entries);

        const cv::Mat &image() const
        {
            return image_;
        }
        /// \brief Writes the image as PNG atomically. \throws InputError naming the path on failure.
        void save(const std::string &path) const;

    private:
        GridGeometry geometry_;
        int scale_ = 1;
        cv::Mat image_;
    };

    /// \brief Colour (BGR) of a traversability probability in [0, 1].
    cv::Scalar traversabilityColour(double probability);

    /// \brief A ground-truth BEV (255 traversable, 0 not, 128 unknown) in colours: green, red, grey.
    cv::Mat colourGroundTruth(const cv::Mat &truth);
    /// \brief A prediction image (traversability/<stem>.png: 0..254 = round(254 T), 255 unobserved) in the
    /// traversabilityColour() scale, unobserved black.
    cv::Mat colourPrediction(const cv::Mat &codes);
    /// \brief `image` scaled to an `edge` x `edge` [px] tile (nearest neighbour; dark grey when empty) with a
    /// caption in its top-left corner, for montages.
    cv::Mat captionedTile(const cv::Mat &image, const std::string &caption, int edge = 300);
}  // namespace trav::app
