#pragma once
/// \file
/// \brief Internal helpers shared by the map_server and recorded-map writers.

#include "trav/core/TraversabilityMap.h"
#include "trav/io/MapServerIO.h"

#include <opencv2/core.hpp>

#include <string>

namespace trav::io::detail
{
    /// \brief The classic ROS trinary thresholds written by trav (205 reads back as unknown).
    constexpr double kTrinaryOccupiedThresh = 0.65;
    constexpr double kTrinaryFreeThresh = 0.196;
    /// \brief Pixel values of the trinary image: occupied, unknown, free.
    constexpr unsigned char kTrinaryOccupiedPixel = 0;
    constexpr unsigned char kTrinaryUnknownPixel = 205;
    constexpr unsigned char kTrinaryFreePixel = 254;

    /// \brief The 8-bit grey trinary image of a map (row 0 = top): lethal 0, unobserved 205, else 254.
    cv::Mat trinaryImage(const TraversabilityMap &map);

    /// \brief The standard map_server keys as YAML text (one per line, no trailing block).
    std::string mapServerYamlText(const std::string &image_name, const GridGeometry &geometry, MapMode mode,
                                  bool negate, double occupied_thresh, double free_thresh);

    /// \brief The geometry of a map_server map whose image is `cols` x `rows` pixels.
    GridGeometry geometryOf(const MapServerMetadata &metadata, int cols, int rows);

    /// \brief "image '<image>' named by field '<field>' of '<yaml>'", for messages.
    std::string describeImage(const std::string &image, const std::string &field, const std::string &yaml);
}  // namespace trav::io::detail
