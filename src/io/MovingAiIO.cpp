#include "trav/io/MovingAiIO.h"

#include "trav/core/Error.h"
#include "trav/core/InputLimits.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <utility>

namespace trav::io
{
    namespace
    {
        /// Reads a text file line by line, counting lines (1-based) and dropping a trailing '\r'.
        class LineReader
        {
        public:
            explicit LineReader(const std::string &path) : path_(path), in_((requireRegularFile(path, "'" + path + "'"), path))
            {
                if (!in_)
                    throw InputError("'" + path + "': cannot open the file");
            }
            bool next(std::string &line)
            {
                if (!std::getline(in_, line))
                    return false;
                ++number_;
                if (!line.empty() && line.back() == '\r')
                    line.pop_back();
                return true;
            }
            int lineNumber() const
            {
                return number_;
            }
            [[noreturn]] void fail(const std::string &why) const
            {
                throw InputError("'" + path_ + "', line " + std::to_string(number_) + ": " + why);
            }

        private:
            std::string path_;
            std::ifstream in_;
            int number_ = 0;
        };

        std::vector<std::string> splitWords(const std::string &line)
        {
            std::istringstream words(line);
            std::vector<std::string> out;
            for (std::string word; words >> word;)
                out.push_back(word);
            return out;
        }

        bool parseInt(const std::string &text, int &value)
        {
            if (text.empty() || text.size() > 9)
                return false;
            for (const char c : text)
                if (std::isdigit(static_cast<unsigned char>(c)) == 0)
                    return false;
            value = std::stoi(text);
            return true;
        }

        struct MapSize
        {
            int width = 0;
            int height = 0;
        };

        void readSizeLine(LineReader &lines, const std::string &line, MapSize &size)
        {
            const std::vector<std::string> words = splitWords(line);
            if (words.size() != 2 || (words[0] != "height" && words[0] != "width"))
                lines.fail("header field 'height' or 'width' expected as 'height <rows>' / 'width <columns>', got '" +
                           line + "'");
            int &target = words[0] == "height" ? size.height : size.width;
            if (target != 0)
                lines.fail("header field '" + words[0] + "' given twice");
            if (!parseInt(words[1], target) || target <= 0)
                lines.fail("header field '" + words[0] + "' must be a positive integer, got '" + words[1] + "'");
        }

        MapSize readHeader(LineReader &lines)
        {
            std::string line;
            if (!lines.next(line))
                lines.fail("empty file: header field 'type' expected ('type octile')");
            const std::vector<std::string> type = splitWords(line);
            if (type.size() != 2 || type[0] != "type")
                lines.fail("header field 'type' expected as 'type octile', got '" + line + "'");
            if (type[1] != "octile")
                lines.fail("header field 'type': unsupported map type '" + type[1] + "' (expected octile)");
            MapSize size;
            for (int i = 0; i < 2; ++i)
            {
                if (!lines.next(line))
                    lines.fail("header ends early: fields 'height' and 'width' expected");
                readSizeLine(lines, line, size);
            }
            if (!lines.next(line) || splitWords(line) != std::vector<std::string>{"map"})
                lines.fail("header line 'map' expected before the map rows, got '" + line + "'");
            return size;
        }

        std::string describeCharacter(char c)
        {
            char code[8];
            std::snprintf(code, sizeof(code), "0x%02X", static_cast<unsigned char>(c));
            if (std::isprint(static_cast<unsigned char>(c)) != 0)
                return "'" + std::string(1, c) + "' (" + code + ")";
            return code;
        }

        void setTerrain(TraversabilityMap &map, const CellIndex &cell, char c, const MovingAiOptions &options,
                        const LineReader &lines, int column)
        {
            switch (c)
            {
                case '.':
                case 'G':
                    map.setObserved(cell, 1.0F);
                    return;
                case '@':
                case 'O':
                case 'T':
                case 'W':
                    map.setObserved(cell, 0.0F, true);
                    return;
                case 'S':
                    map.setObserved(cell, options.swamp_probability);
                    return;
                default:
                    lines.fail("column " + std::to_string(column + 1) + ": unknown terrain character " +
                               describeCharacter(c) + " (expected one of . G @ O T S W)");
            }
        }

        void readRows(LineReader &lines, const MapSize &size, TraversabilityMap &map, const MovingAiOptions &options)
        {
            std::string line;
            for (int row = 0; row < size.height; ++row)
            {
                if (!lines.next(line))
                    lines.fail("expected " + std::to_string(size.height) + " map rows (header field 'height'), found " +
                               std::to_string(row));
                if (static_cast<int>(line.size()) != size.width)
                    lines.fail("map row " + std::to_string(row + 1) + " has " + std::to_string(line.size()) +
                               " characters, expected " + std::to_string(size.width) + " (header field 'width')");
                const int y = size.height - 1 - row;
                for (int x = 0; x < size.width; ++x)
                    setTerrain(map, {x, y}, line[static_cast<std::size_t>(x)], options, lines, x);
            }
            while (lines.next(line))
                if (!splitWords(line).empty())
                    lines.fail("more map rows than the header field 'height' (" + std::to_string(size.height) +
                               ") announces");
        }
        void requireValidPlacement(const std::string &path, double resolution, const Eigen::Vector2d &origin)
        {
            try
            {
                GridGeometry(resolution, origin, 1, 1);
            }
            catch (const InputError &e)
            {
                throw InputError("loadMovingAiMap('" + path + "'): " + e.what());
            }
        }

        /// Scenario fields are tab-separated (map names may then hold spaces), else space-separated.
        std::vector<std::string> splitScenarioFields(const std::string &line)
        {
            if (line.find('\t') == std::string::npos)
                return splitWords(line);
            std::vector<std::string> fields;
            std::istringstream in(line);
            for (std::string field; std::getline(in, field, '\t');)
                fields.push_back(field);
            if (splitWords(line).empty())
                fields.clear();
            return fields;
        }

        int scenarioInt(const LineReader &lines, const std::string &text, const char *field)
        {
            int value = 0;
            if (!parseInt(text, value))
                lines.fail(std::string("field '") + field + "' must be a non-negative integer, got '" + text + "'");
            return value;
        }

        double scenarioLength(const LineReader &lines, const std::string &text)
        {
            std::size_t used = 0;
            double value = -1.0;
            try
            {
                value = std::stod(text, &used);
            }
            catch (const std::exception &)
            {
                used = 0;
            }
            if (used != text.size() || !std::isfinite(value) || value < 0.0)
                lines.fail("field 'optimal length' must be a finite number >= 0, got '" + text + "'");
            return value;
        }

        void requireOnMap(const LineReader &lines, const MovingAiScenario &s, int column, int row, const char *what)
        {
            if (column >= s.map_width || row >= s.map_height)
                lines.fail(std::string(what) + " (" + std::to_string(column) + ", " + std::to_string(row) +
                           ") lies outside the " + std::to_string(s.map_width) + " x " + std::to_string(s.map_height) +
                           " map");
        }

        MovingAiScenario parseScenario(const LineReader &lines, const std::vector<std::string> &fields)
        {
            constexpr std::size_t kFields = 9;
            if (fields.size() != kFields)
                lines.fail("a scenario has 9 fields (bucket, map, width, height, start x, start y, goal x, goal y, "
                           "optimal length), got " +
                           std::to_string(fields.size()));
            MovingAiScenario s;
            s.bucket = scenarioInt(lines, fields[0], "bucket");
            s.map = fields[1];
            s.map_width = scenarioInt(lines, fields[2], "map width");
            s.map_height = scenarioInt(lines, fields[3], "map height");
            s.start_column = scenarioInt(lines, fields[4], "start x");
            s.start_row = scenarioInt(lines, fields[5], "start y");
            s.goal_column = scenarioInt(lines, fields[6], "goal x");
            s.goal_row = scenarioInt(lines, fields[7], "goal y");
            s.optimal_length = scenarioLength(lines, fields[8]);
            requireOnMap(lines, s, s.start_column, s.start_row, "start");
            requireOnMap(lines, s, s.goal_column, s.goal_row, "goal");
            return s;
        }
    }  // namespace

    std::string MovingAiOptions::validate() const
    {
        if (!(swamp_probability >= 0.0F && swamp_probability <= 1.0F))
            return "swamp_probability must lie in [0, 1], got " + std::to_string(swamp_probability);
        return {};
    }

    TraversabilityMap loadMovingAiMap(const std::string &path, double resolution, const Eigen::Vector2d &origin,
                                      const MovingAiOptions &options)
    {
        throwIfInvalid(options, "loadMovingAiMap('" + path + "')");
        requireValidPlacement(path, resolution, origin);
        LineReader lines(path);
        const MapSize size = readHeader(lines);
        // Checked before the map is allocated: a header may declare far more cells than the file holds.
        std::error_code error;
        const std::uintmax_t bytes = std::filesystem::file_size(path, error);
        if (!error && static_cast<std::uintmax_t>(size.width) * static_cast<std::uintmax_t>(size.height) > bytes)
            lines.fail("the header declares " + std::to_string(size.width) + " x " + std::to_string(size.height) +
                       " cells, but the file holds only " + std::to_string(bytes) + " bytes");
        TraversabilityMap map = [&] {
            try
            {
                return TraversabilityMap(GridGeometry(resolution, origin, size.width, size.height));
            }
            catch (const InputError &e)
            {
                lines.fail(e.what());
            }
        }();
        readRows(lines, size, map, options);
        return map;
    }

    std::vector<MovingAiScenario> loadMovingAiScenarios(const std::string &path)
    {
        LineReader lines(path);
        std::vector<MovingAiScenario> scenarios;
        std::string line;
        bool first = true;
        while (lines.next(line))
        {
            const std::vector<std::string> fields = splitScenarioFields(line);
            if (fields.empty())
                continue;
            if (std::exchange(first, false) && fields[0] == "version")
                continue;
            scenarios.push_back(parseScenario(lines, fields));
        }
        if (lines.lineNumber() == 0)
            throw InputError("'" + path + "': empty scenario file (expected 'version 1' and scenario lines)");
        return scenarios;
    }
}  // namespace trav::io
