#include "trav/io/CostmapExport.h"

#include "ImageFiles.h"
#include "MapServerDetail.h"

#include "trav/core/Error.h"
#include "trav/io/AtomicFile.h"

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

namespace trav::io
{
    namespace
    {
        struct Offset
        {
            int dx;
            int dy;
        };

        /// The cell offsets whose centres lie within `radius` [m] of a cell's centre (itself excluded).
        std::vector<Offset> discOffsets(double radius, double resolution)
        {
            // A relative tolerance so that a radius of exactly k cells includes the k-th cell.
            const double reach = radius / resolution * (1.0 + 1e-9);
            const int extent = static_cast<int>(std::floor(reach));
            std::vector<Offset> offsets;
            for (int dy = -extent; dy <= extent; ++dy)
                for (int dx = -extent; dx <= extent; ++dx)
                    if ((dx != 0 || dy != 0) && std::hypot(dx, dy) <= reach)
                        offsets.push_back({dx, dy});
            return offsets;
        }

        /// True when some 4-neighbour on the grid is not lethal. Only such lethal cells can be the nearest
        /// lethal cell of a non-lethal one (a step towards it from an interior cell is closer and lethal).
        bool onLethalBoundary(const TraversabilityMap &map, int x, int y)
        {
            const GridGeometry &g = map.geometry();
            const int neighbours[4][2] = {{x - 1, y}, {x + 1, y}, {x, y - 1}, {x, y + 1}};
            for (const auto &n : neighbours)
                if (g.contains(CellIndex{n[0], n[1]}) && map.lethalLayer()(n[0], n[1]) == 0)
                    return true;
            return false;
        }

        void markInscribed(const TraversabilityMap &map, double radius, Nav2CostLayer &costs)
        {
            const std::vector<Offset> offsets = discOffsets(radius, map.geometry().resolution());
            const GridGeometry &g = map.geometry();
            for (int y = 0; y < g.sizeY(); ++y)
                for (int x = 0; x < g.sizeX(); ++x)
                {
                    if (map.lethalLayer()(x, y) == 0 || !onLethalBoundary(map, x, y))
                        continue;
                    for (const Offset &o : offsets)
                    {
                        const CellIndex cell{x + o.dx, y + o.dy};
                        if (!g.contains(cell))
                            continue;
                        std::uint8_t &cost = costs(cell.x, cell.y);
                        if (cost <= nav2_cost::kMaxTraversable)
                            cost = nav2_cost::kInscribed;
                    }
                }
        }

        cv::Mat costImage(const Nav2CostLayer &costs)
        {
            const int rows = static_cast<int>(costs.cols());
            const int cols = static_cast<int>(costs.rows());
            cv::Mat image(rows, cols, CV_8UC4);
            for (int row = 0; row < rows; ++row)
                for (int col = 0; col < cols; ++col)
                {
                    const std::uint8_t cost = costs(col, rows - 1 - row);
                    const std::uint8_t alpha = cost == nav2_cost::kUnknown ? 0 : 255;
                    image.at<cv::Vec4b>(row, col) = cv::Vec4b(cost, cost, cost, alpha);
                }
            return image;
        }
    }  // namespace

    std::string CostmapExportOptions::validate() const
    {
        if (!std::isfinite(inscribed_radius) || inscribed_radius < 0.0)
            return "inscribed_radius must be finite and >= 0 [m], got " + std::to_string(inscribed_radius);
        return {};
    }

    std::uint8_t traversabilityCost(float probability)
    {
        const double p = std::clamp(static_cast<double>(probability), 0.0, 1.0);
        return static_cast<std::uint8_t>(std::lround(nav2_cost::kMaxTraversable * (1.0 - p)));
    }

    Nav2CostLayer costmapValues(const TraversabilityMap &map, const CostmapExportOptions &options)
    {
        throwIfInvalid(options, "CostmapExportOptions");
        const GridGeometry &g = map.geometry();
        Nav2CostLayer costs(g.sizeX(), g.sizeY());
        for (int y = 0; y < g.sizeY(); ++y)
            for (int x = 0; x < g.sizeX(); ++x)
            {
                if (map.observedLayer()(x, y) == 0)
                    costs(x, y) = nav2_cost::kUnknown;
                else if (map.lethalLayer()(x, y) != 0)
                    costs(x, y) = nav2_cost::kLethal;
                else
                    costs(x, y) = traversabilityCost(map.probabilityLayer()(x, y));
            }
        if (options.inscribed_radius > 0.0)
            markInscribed(map, options.inscribed_radius, costs);
        return costs;
    }

    void exportNav2Costmap(const TraversabilityMap &map, const std::string &yaml_path,
                           const CostmapExportOptions &options)
    {
        throwIfInvalid(options, "exportNav2Costmap('" + yaml_path + "')");
        const std::string image_path = detail::withoutExtension(yaml_path) + ".png";
        const cv::Mat image = costImage(costmapValues(map, options));
        const std::string yaml =
            detail::mapServerYamlText(detail::fileNameOf(image_path), map.geometry(), MapMode::Scale, true, 1.0, 0.0);
        writeFilesAtomically({
            {image_path,
             [&](const std::string &temp) {
                 detail::writeImageFile(temp, image_path, image, {cv::IMWRITE_PNG_COMPRESSION, 9});
             }},
            {yaml_path, [&](const std::string &temp) { detail::writeTextFile(temp, yaml_path, yaml); }},
        });
    }
}  // namespace trav::io
