#include "EvalFiles.h"

#include "../common/YamlFile.h"

#include "trav/core/Error.h"
#include "trav/core/InputLimits.h"
#include "trav/io/ImageFile.h"

#include <opencv2/imgcodecs.hpp>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

namespace trav::eval::detail
{
    namespace
    {
        namespace fs = std::filesystem;

        std::vector<std::string> splitCsv(const std::string &line)
        {
            std::vector<std::string> cells;
            std::string cell;
            std::istringstream in(line);
            while (std::getline(in, cell, ','))
                cells.push_back(cell);
            if (!line.empty() && line.back() == ',')
                cells.emplace_back();
            return cells;
        }

        std::string trimmed(std::string text)
        {
            while (!text.empty() && (text.back() == '\r' || text.back() == ' ' || text.back() == '\t'))
                text.pop_back();
            std::size_t first = 0;
            while (first < text.size() && (text[first] == ' ' || text[first] == '\t'))
                ++first;
            return text.substr(first);
        }

        std::string stringField(const YAML::Node &node, const std::string &field, const std::string &path)
        {
            if (!node.IsScalar())
                throw InputError("'" + path + "': field '" + field + "' must be a string");
            return node.as<std::string>();
        }
    }  // namespace

    cv::Mat readGray8(const std::string &path, const std::string &what, int cells)
    {
        const cv::Mat image = io::readImage(path, cv::IMREAD_UNCHANGED, what);
        if (image.depth() != CV_8U || image.channels() != 1)
            throw InputError(what + ": must be 8-bit single channel, is " + std::to_string(8 * image.elemSize1()) +
                             "-bit with " + std::to_string(image.channels()) + " channel(s)");
        if (cells > 0 && (image.rows != cells || image.cols != cells))
            throw InputError(what + ": is " + std::to_string(image.cols) + " x " + std::to_string(image.rows) +
                             " cells, the standard BEV is " + std::to_string(cells) + " x " + std::to_string(cells));
        return image;
    }

    void writePng(const std::string &temp_path, const std::string &target, const cv::Mat &image)
    {
        bool written = false;
        try
        {
            written = cv::imwrite(temp_path, image);
        }
        catch (const cv::Exception &e)
        {
            throw InputError("cannot write image '" + target + "': " + e.what());
        }
        if (!written)
            throw InputError("cannot write image '" + target + "': OpenCV could not write it");
    }

    std::vector<FrameRow> readFrameStems(const std::string &path)
    {
        std::error_code error;
        if (!fs::is_regular_file(path, error))
            throw InputError("frames file '" + path + "': file does not exist");
        std::ifstream in(path);
        if (!in)
            throw InputError("frames file '" + path + "': cannot be read");
        std::string line;
        if (!std::getline(in, line))
            throw InputError("frames file '" + path + "': empty (no header)");
        const std::vector<std::string> header = splitCsv(trimmed(line));
        std::size_t column = header.size();
        bool stem_column = false;
        for (std::size_t i = 0; i < header.size(); ++i)
            if (trimmed(header[i]) == "stem")
            {
                column = i;
                stem_column = true;
            }
        if (!stem_column)
            for (std::size_t i = 0; i < header.size(); ++i)
                if (trimmed(header[i]) == "lidar")
                    column = i;
        if (column == header.size())
            throw InputError("frames file '" + path + "', line 1: header has no 'lidar' column");

        std::vector<FrameRow> frames;
        std::set<std::string> seen;
        std::size_t number = 1;
        while (std::getline(in, line))
        {
            ++number;
            line = trimmed(line);
            if (line.empty())
                continue;
            const std::vector<std::string> cells = splitCsv(line);
            const std::string where = "frames file '" + path + "', line " + std::to_string(number);
            if (cells.size() <= column)
                throw InputError(where + ": has no '" + header[column] + "' cell");
            const std::string cell = trimmed(cells[column]);
            const std::string stem = stem_column ? cell : fs::path(cell).stem().string();
            if (stem.empty() || stem == "." || stem == ".." || stem.find('/') != std::string::npos)
                throw InputError(where + ": '" + cell + "' gives no usable stem");
            if (!seen.insert(stem).second)
                throw InputError(where + ": stem '" + stem + "' appears twice");
            frames.push_back(FrameRow{stem, number});
        }
        return frames;
    }

    DriveLayout readDriveLayout(const std::string &drive_folder)
    {
        DriveLayout layout;
        const std::string path = (fs::path(drive_folder) / "drive.yaml").string();
        std::error_code error;
        if (!fs::exists(path, error))
            return layout;
        const YAML::Node root = yaml_file::load(path, "'" + path + "'");
        if (!root.IsMap())
            throw InputError("'" + path + "': not a YAML mapping");
        if (root["name"])
            layout.name = stringField(root["name"], "name", path);
        if (root["frames"])
            layout.frames_file = stringField(root["frames"], "frames", path);
        if (const YAML::Node gt = root["gt"])
        {
            if (!gt.IsMap() || !gt["folder"])
                throw InputError("'" + path + "': field 'gt' must be a mapping with 'folder'");
            layout.gt_folder = stringField(gt["folder"], "gt.folder", path);
            layout.declares_gt = true;
        }
        layout.declares_point_labels = static_cast<bool>(root["point_labels"]);
        return layout;
    }
}  // namespace trav::eval::detail
