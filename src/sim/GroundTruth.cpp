#include "trav/sim/Simulation.h"

#include "trav/drive/DriveSpec.h"
#include "trav/io/AtomicFile.h"
#include "trav/core/Error.h"

#include <opencv2/imgcodecs.hpp>

#include <charconv>
#include <cmath>
#include <filesystem>

namespace trav::sim
{
    namespace
    {
        constexpr double kWorldMapResolution = 0.2;  ///< [m]
        constexpr int kGroundIterations = 4;

        std::uint8_t valueOf(GroundTruth truth)
        {
            switch (truth)
            {
            case GroundTruth::Traversable:
                return drive::kGtTraversable;
            case GroundTruth::NonTraversable:
                return drive::kGtNonTraversable;
            case GroundTruth::Unknown:
                return drive::kGtUnknown;
            }
            return drive::kGtUnknown;
        }

        /// The world point on the ground whose vehicle-frame (x, y) is `xy`.
        Eigen::Vector3d groundPointUnder(const World &world, const Eigen::Isometry3d &T_world_vehicle,
                                         const Eigen::Vector2d &xy)
        {
            const double up = std::max(0.1, T_world_vehicle.linear()(2, 2));
            double z = 0.0;
            Eigen::Vector3d p = T_world_vehicle * Eigen::Vector3d(xy.x(), xy.y(), z);
            for (int i = 0; i < kGroundIterations; ++i)
            {
                z += (world.heightAt(p.x(), p.y()) - p.z()) / up;
                p = T_world_vehicle * Eigen::Vector3d(xy.x(), xy.y(), z);
            }
            return p;
        }

        /// The shortest decimal text that reads back as `value`.
        std::string shortest(double value)
        {
            char buffer[64];
            const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
            return std::string(buffer, result.ptr);
        }

        cv::Mat worldGroundTruthImage(const World &world)
        {
            const WorldBounds &b = world.bounds();
            const int cols = static_cast<int>(std::lround((b.max_x - b.min_x) / kWorldMapResolution));
            const int rows = static_cast<int>(std::lround((b.max_y - b.min_y) / kWorldMapResolution));
            cv::Mat image(rows, cols, CV_8UC1);
            for (int r = 0; r < rows; ++r)
            {
                const double y = b.min_y + (rows - 1 - r + 0.5) * kWorldMapResolution;
                auto *row = image.ptr<std::uint8_t>(r);
                for (int c = 0; c < cols; ++c)
                    row[c] = valueOf(world.groundTruthAt(b.min_x + (c + 0.5) * kWorldMapResolution, y));
            }
            return image;
        }
    }  // namespace

    cv::Mat groundTruthBev(const World &world, const Eigen::Isometry3d &T_world_vehicle)
    {
        constexpr int n = drive::kBevCells;
        constexpr double res = drive::kBevResolution;
        cv::Mat bev(n, n, CV_8UC1);
        for (int r = 0; r < n; ++r)
        {
            auto *row = bev.ptr<std::uint8_t>(r);
            for (int c = 0; c < n; ++c)
            {
                const Eigen::Vector2d cell((n / 2 - r - 0.5) * res, (n / 2 - c - 0.5) * res);
                const Eigen::Vector3d p = groundPointUnder(world, T_world_vehicle, cell);
                row[c] = valueOf(world.groundTruthAt(p.x(), p.y()));
            }
        }
        return bev;
    }

    void writeWorldGroundTruth(const World &world, const std::string &yaml_path)
    {
        const std::filesystem::path yaml(yaml_path);
        const std::string image_name = yaml.stem().string() + ".png";
        const std::string image_path = (yaml.parent_path() / image_name).string();
        const cv::Mat image = worldGroundTruthImage(world);
        io::writeFileAtomically(image_path, [&image, &image_path](const std::string &temp) {
            if (!cv::imwrite(temp, image))
                throw InputError(image_path + ": cannot write the image");
        });
        const WorldBounds &b = world.bounds();
        const std::string text = "image: " + image_name + "\nmode: raw\nresolution: " + shortest(kWorldMapResolution) +
                                 "\norigin: [" + shortest(b.min_x) + ", " + shortest(b.min_y) +
                                 ", 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
        io::writeTextFileAtomically(yaml_path, text);
    }
}  // namespace trav::sim
