#include "MapRendering.h"

#include "trav/core/Error.h"
#include "trav/io/AtomicFile.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace trav::app
{
    cv::Scalar traversabilityColour(double probability)
    {
        const double p = std::clamp(probability, 0.0, 1.0);
        // Red -> yellow -> green, darkened a little so drawn paths stand out.
        const double red = p < 0.5 ? 1.0 : 2.0 * (1.0 - p);
        const double green = p < 0.5 ? 2.0 * p : 1.0;
        return {40.0, 200.0 * green + 20.0, 200.0 * red + 20.0};
    }

    MapCanvas::MapCanvas(const TraversabilityMap &map, int min_size_px) : geometry_(map.geometry())
    {
        const int larger = std::max(geometry_.sizeX(), geometry_.sizeY());
        scale_ = std::max(1, (min_size_px + larger - 1) / larger);
        image_.create(geometry_.sizeY() * scale_, geometry_.sizeX() * scale_, CV_8UC3);
        for (int y = 0; y < geometry_.sizeY(); ++y)
            for (int x = 0; x < geometry_.sizeX(); ++x)
            {
                const CellIndex cell{x, y};
                cv::Scalar colour(128, 128, 128);
                if (map.observed(cell))
                    colour = map.lethal(cell) ? cv::Scalar(0, 0, 0) : traversabilityColour(map.probability(cell));
                const int row = (geometry_.sizeY() - 1 - y) * scale_;
                image_(cv::Rect(x * scale_, row, scale_, scale_)).setTo(colour);
            }
    }

    cv::Point MapCanvas::toPixel(double x, double y) const
    {
        const double u = (x - geometry_.origin().x()) / geometry_.resolution() * scale_;
        const double v = (geometry_.upperCorner().y() - y) / geometry_.resolution() * scale_;
        return {static_cast<int>(std::lround(u)), static_cast<int>(std::lround(v))};
    }

    void MapCanvas::drawPath(const std::vector<curves::Pose2D> &poses, const cv::Scalar &colour, int thickness)
    {
        std::vector<cv::Point> points;
        points.reserve(poses.size());
        for (const auto &pose : poses)
            points.push_back(toPixel(pose.x, pose.y));
        if (points.size() >= 2)
            cv::polylines(image_, points, false, colour, thickness, cv::LINE_AA);
    }

    void MapCanvas::drawFootprints(const std::vector<curves::Pose2D> &poses, const plugin::VehicleFootprint &footprint,
                                   double spacing, const cv::Scalar &colour)
    {
        double travelled = spacing;  // draw the first pose
        for (std::size_t i = 0; i < poses.size(); ++i)
        {
            if (i > 0)
                travelled += std::hypot(poses[i].x - poses[i - 1].x, poses[i].y - poses[i - 1].y);
            if (travelled < spacing && i + 1 != poses.size())
                continue;
            travelled = 0.0;
            std::vector<cv::Point> outline;
            for (const auto &corner : footprint.corners(poses[i].x, poses[i].y, poses[i].yaw))
                outline.push_back(toPixel(corner.x(), corner.y()));
            cv::polylines(image_, outline, true, colour, 1, cv::LINE_AA);
        }
    }

    void MapCanvas::drawPose(const curves::Pose2D &pose, const cv::Scalar &colour, const std::string &label)
    {
        const cv::Point at = toPixel(pose.x, pose.y);
        const int radius = std::max(4, scale_ * 3);
        cv::circle(image_, at, radius, colour, cv::FILLED, cv::LINE_AA);
        const cv::Point tip(at.x + static_cast<int>(std::lround(3.0 * radius * std::cos(pose.yaw))),
                            at.y - static_cast<int>(std::lround(3.0 * radius * std::sin(pose.yaw))));
        cv::arrowedLine(image_, at, tip, colour, 2, cv::LINE_AA, 0, 0.3);
        cv::putText(image_, label, {at.x + radius + 2, at.y - radius - 2}, cv::FONT_HERSHEY_SIMPLEX, 0.5,
                    cv::Scalar(255, 255, 255), 2, cv::LINE_AA);
        cv::putText(image_, label, {at.x + radius + 2, at.y - radius - 2}, cv::FONT_HERSHEY_SIMPLEX, 0.5, colour, 1,
                    cv::LINE_AA);
    }

    void MapCanvas::drawLegend(const std::vector<std::pair<std::string, cv::Scalar>> &entries)
    {
        int y = 18;
        for (const auto &[text, colour] : entries)
        {
            cv::rectangle(image_, {6, y - 10}, {18, y + 2}, colour, cv::FILLED);
            cv::putText(image_, text, {24, y}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(255, 255, 255), 3, cv::LINE_AA);
            cv::putText(image_, text, {24, y}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(20, 20, 20), 1, cv::LINE_AA);
            y += 18;
        }
    }

    void MapCanvas::save(const std::string &path) const
    {
        writePngAtomically(path, image_);
    }

    void writePngAtomically(const std::string &path, const cv::Mat &image)
    {
        io::writeFileAtomically(path, [&image, &path](const std::string &temp) {
            if (!cv::imwrite(temp, image))
                throw InputError("cannot write the PNG image '" + path + "'");
        });
    }

    cv::Mat colourGroundTruth(const cv::Mat &truth)
    {
        cv::Mat colour(truth.size(), CV_8UC3, cv::Scalar(128, 128, 128));
        colour.setTo(cv::Scalar(60, 180, 60), truth == 255);
        colour.setTo(cv::Scalar(50, 50, 220), truth == 0);
        return colour;
    }

    cv::Mat colourPrediction(const cv::Mat &codes)
    {
        cv::Mat colour(codes.size(), CV_8UC3, cv::Scalar(0, 0, 0));
        for (int row = 0; row < codes.rows; ++row)
            for (int col = 0; col < codes.cols; ++col)
            {
                const int code = codes.at<std::uint8_t>(row, col);
                if (code == 255)
                    continue;
                const cv::Scalar c = traversabilityColour(code / 254.0);
                colour.at<cv::Vec3b>(row, col) = cv::Vec3b(static_cast<std::uint8_t>(c[0]), static_cast<std::uint8_t>(c[1]),
                                                           static_cast<std::uint8_t>(c[2]));
            }
        return colour;
    }

    cv::Mat captionedTile(const cv::Mat &image, const std::string &caption, int edge)
    {
        cv::Mat resized;
        if (image.empty())
            resized = cv::Mat(edge, edge, CV_8UC3, cv::Scalar(40, 40, 40));
        else
            cv::resize(image, resized, cv::Size(edge, edge), 0, 0, cv::INTER_NEAREST);
        cv::putText(resized, caption, {6, 18}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 3, cv::LINE_AA);
        cv::putText(resized, caption, {6, 18}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
        return resized;
    }
}  // namespace trav::app
