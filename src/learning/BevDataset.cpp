#include "trav/learning/BevDataset.h"

#include "trav/core/Error.h"
#include "trav/core/InputLimits.h"

#include <ATen/ATen.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

namespace trav::learning
{
    namespace fs = std::filesystem;

    namespace
    {
        // The bev_geom layout: duplicates of include/trav/bev/BevFiles.h (keep them equal).
        constexpr double kGeomMillimetresPerMetre = 1000.0;
        constexpr int kGeomHeightOffset = 32768;
        constexpr std::uint16_t kGeomObservedBit = 0x8000;
        constexpr std::uint16_t kGeomColouredBit = 0x4000;
        constexpr std::uint16_t kGeomDensityMask = 0x3FFF;
        constexpr float kInv255 = 1.0f / 255.0f;

        std::string trim(const std::string &s)
        {
            const auto first = s.find_first_not_of(" \t\r\n");
            if (first == std::string::npos)
                return "";
            return s.substr(first, s.find_last_not_of(" \t\r\n") - first + 1);
        }

        std::vector<std::string> splitCsv(const std::string &line)
        {
            std::vector<std::string> cells;
            std::stringstream stream(line);
            std::string cell;
            while (std::getline(stream, cell, ','))
                cells.push_back(trim(cell));
            if (!line.empty() && line.back() == ',')
                cells.emplace_back();
            return cells;
        }

        cv::Mat readImage(const std::string &path, int depth, int channels, const NetworkConfig &config)
        {
            requireImageWithinLimits(path, path);
            cv::Mat image = cv::imread(path, cv::IMREAD_UNCHANGED);
            if (image.empty())
                throw InputError(path + ": unreadable image");
            if (image.depth() != depth || image.channels() != channels)
                throw InputError(path + ": must be " + (depth == CV_8U ? "8" : "16") + "-bit with " +
                                 std::to_string(channels) + " channel(s), got " +
                                 (image.depth() == CV_8U ? "8" : image.depth() == CV_16U ? "16" : "other") +
                                 "-bit with " + std::to_string(image.channels()));
            if (image.rows != config.bev_rows || image.cols != config.bev_cols)
                throw InputError(path + ": is " + std::to_string(image.rows) + " x " + std::to_string(image.cols) +
                                 ", the BEV configuration is " + std::to_string(config.bev_rows) + " x " +
                                 std::to_string(config.bev_cols));
            return image;
        }
    }  // namespace

    BevDataset::BevDataset(const std::vector<std::string> &dirs, const NetworkConfig &config) : config_(config)
    {
        throwIfInvalid(config, "BEV dataset: network config");
        for (std::size_t d = 0; d < dirs.size(); ++d)
        {
            const std::string index = (fs::path(dirs[d]) / "index.csv").string();
            if (fs::is_directory(index))
                throw InputError(index + ": a folder, not the dataset index");
            std::ifstream in(index);
            if (!in)
                throw InputError(index + ": missing (is " + dirs[d] + " a folder written by `trav bev`?)");
            std::string line;
            if (!std::getline(in, line))
                throw InputError(index + ": empty (no header row)");
            const std::vector<std::string> header = splitCsv(line);
            const auto column = [&](const char *name) {
                const auto it = std::find(header.begin(), header.end(), name);
                if (it == header.end())
                    throw InputError(index + ": no '" + name + "' column in the header '" + line + "'");
                return static_cast<std::size_t>(it - header.begin());
            };
            const std::size_t stem_col = column("stem");
            const std::size_t stamp_col = column("stamp");
            const auto traversable_it = std::find(header.begin(), header.end(), "traversable_cells");
            const bool has_traversable = traversable_it != header.end();
            const auto traversable_col = static_cast<std::size_t>(traversable_it - header.begin());
            std::set<std::string> stems;
            int row = 1;
            while (std::getline(in, line))
            {
                ++row;
                if (trim(line).empty())
                    continue;
                const std::vector<std::string> cells = splitCsv(line);
                if (cells.size() <= std::max(stem_col, stamp_col))
                    throw InputError(index + ": row " + std::to_string(row) + " has " + std::to_string(cells.size()) +
                                     " cells, fewer than the header's");
                BevFrame frame{dirs[d], cells[stem_col], 0.0, d};
                char *end = nullptr;
                frame.stamp = std::strtod(cells[stamp_col].c_str(), &end);
                if (cells[stamp_col].empty() || *end != '\0' || !std::isfinite(frame.stamp))
                    throw InputError(index + ": row " + std::to_string(row) + ": bad stamp '" + cells[stamp_col] + "'");
                if (frame.stem.empty() || frame.stem.find('/') != std::string::npos)
                    throw InputError(index + ": row " + std::to_string(row) + ": bad stem '" + frame.stem + "'");
                if (has_traversable)
                {
                    const std::string &text = traversable_col < cells.size() ? cells[traversable_col] : std::string();
                    frame.traversable_cells = std::strtol(text.c_str(), &end, 10);
                    if (text.empty() || *end != '\0' || frame.traversable_cells < 0)
                        throw InputError(index + ": row " + std::to_string(row) + ": bad traversable_cells '" + text + "'");
                }
                if (!stems.insert(frame.stem).second)
                    throw InputError(index + ": row " + std::to_string(row) + ": duplicate stem '" + frame.stem + "'");
                frames_.push_back(frame);
            }
        }
        if (frames_.empty())
            throw InputError("BEV dataset: no frame in the index.csv of the folder(s) given");
    }

    BevSample BevDataset::load(std::size_t index) const
    {
        const BevFrame &f = frames_.at(index);
        const fs::path dir(f.dir);
        const std::string file = f.stem + ".png";
        const cv::Mat bgr = readImage((dir / "bev_rgb" / file).string(), CV_8U, 3, config_);
        const int rows = config_.bev_rows, cols = config_.bev_cols;
        const int channels = config_.inputChannels();
        at::Tensor input = at::empty({channels, rows, cols}, at::kFloat);
        float *out = input.data_ptr<float>();
        const std::size_t plane = static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols);
        for (int r = 0; r < rows; ++r)
        {
            const auto *row = bgr.ptr<cv::Vec3b>(r);
            for (int c = 0; c < cols; ++c)
            {
                const std::size_t i = static_cast<std::size_t>(r) * static_cast<std::size_t>(cols) + static_cast<std::size_t>(c);
                for (int k = 0; k < 3; ++k)  // B, G, R -> R, G, B
                    out[static_cast<std::size_t>(k) * plane + i] = row[c][2 - k] * kInv255;
            }
        }
        const cv::Mat geom = readImage((dir / "bev_geom" / file).string(), CV_16U, 4, config_);
        at::Tensor observed = at::empty({rows, cols}, at::kBool);
        bool *seen = observed.data_ptr<bool>();
        const bool geometry = config_.channels == InputChannels::RgbAndGeometry;
        for (int r = 0; r < rows; ++r)
        {
            const auto *row = geom.ptr<cv::Vec<std::uint16_t, 4>>(r);
            for (int c = 0; c < cols; ++c)
            {
                const std::size_t i = static_cast<std::size_t>(r) * static_cast<std::size_t>(cols) + static_cast<std::size_t>(c);
                const auto &v = row[c];
                seen[i] = (v[3] & kGeomObservedBit) != 0;
                if (!geometry)
                    continue;
                const auto height = [](std::uint16_t code) {
                    return static_cast<float>((static_cast<int>(code) - kGeomHeightOffset) / kGeomMillimetresPerMetre);
                };
                // OpenCV channels 2, 1, 0 = PNG R, G, B = height_max, height_min, height_mean; 3 = flags | density.
                out[3 * plane + i] = height(v[2]);
                out[4 * plane + i] = height(v[1]);
                out[5 * plane + i] = height(v[0]);
                out[6 * plane + i] = std::log1p(static_cast<float>(v[3] & kGeomDensityMask));
                out[7 * plane + i] = seen[i] ? 1.0f : 0.0f;
                out[8 * plane + i] = (v[3] & kGeomColouredBit) != 0 ? 1.0f : 0.0f;
            }
        }
        const std::string label_path = (dir / "labels" / file).string();
        const cv::Mat label_image = readImage(label_path, CV_8U, 1, config_);
        at::Tensor label = at::empty({rows, cols}, at::kByte);
        std::uint8_t *labels = label.data_ptr<std::uint8_t>();
        for (int r = 0; r < rows; ++r)
        {
            const auto *row = label_image.ptr<std::uint8_t>(r);
            for (int c = 0; c < cols; ++c)
            {
                const std::uint8_t v = row[c];
                if (v != kLabelTraversable && v != kLabelNonTraversable && v != kLabelUnlabelled)
                    throw InputError(label_path + ": value " + std::to_string(v) + " at row " + std::to_string(r) +
                                     ", column " + std::to_string(c) + " (must be 0, 128 or 255)");
                labels[static_cast<std::size_t>(r) * static_cast<std::size_t>(cols) + static_cast<std::size_t>(c)] = v;
            }
        }
        return {input, label, observed};
    }

    DatasetSplit BevDataset::splitByTime(double train_fraction, double validation_fraction) const
    {
        if (!(train_fraction > 0.0 && train_fraction < 1.0))
            throw InputError("train_fraction: must be in (0, 1), got " + std::to_string(train_fraction));
        if (!(validation_fraction >= 0.0 && validation_fraction < 1.0))
            throw InputError("validation_fraction: must be in [0, 1), got " + std::to_string(validation_fraction));
        DatasetSplit split;
        std::size_t drives = 0;
        for (const auto &f : frames_)
            drives = std::max(drives, f.drive + 1);
        for (std::size_t d = 0; d < drives; ++d)
        {
            std::vector<std::size_t> ids;
            for (std::size_t i = 0; i < frames_.size(); ++i)
                if (frames_[i].drive == d)
                    ids.push_back(i);
            std::stable_sort(ids.begin(), ids.end(),
                             [&](std::size_t a, std::size_t b) { return frames_[a].stamp < frames_[b].stamp; });
            const auto train = static_cast<std::size_t>(std::floor(train_fraction * static_cast<double>(ids.size()) + 1e-9));
            // The validation frames are the training part's last ones: the nearest in time to the rest of it
            // that are not in it, so they measure generalisation along the drive, not memorisation.
            std::size_t validation = 0;
            if (validation_fraction > 0.0 && train >= 2)
                validation = std::clamp<std::size_t>(
                    static_cast<std::size_t>(std::lround(validation_fraction * static_cast<double>(train))), 1, train - 1);
            const auto fit_end = ids.begin() + static_cast<std::ptrdiff_t>(train - validation);
            const auto train_end = ids.begin() + static_cast<std::ptrdiff_t>(train);
            split.train.insert(split.train.end(), ids.begin(), fit_end);
            split.validation.insert(split.validation.end(), fit_end, train_end);
            split.test.insert(split.test.end(), train_end, ids.end());
        }
        return split;
    }
}  // namespace trav::learning
