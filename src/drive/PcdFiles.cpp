// The only translation unit of trav::drive that sees PCL.
#include "SweepFiles.h"

#include "trav/core/Error.h"
#include "trav/core/InputLimits.h"

#include <pcl/PCLPointCloud2.h>
#include <pcl/io/pcd_io.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

namespace trav::drive::detail
{
    namespace
    {
        /// Longest header we read before giving up on finding its DATA line.
        constexpr std::size_t kMaxHeaderLines = 64;

        /// What trav checks of a PCD header before handing the file to PCL.
        struct PcdHeader
        {
            std::vector<std::string> fields;
            std::vector<std::string> sizes;
            std::vector<std::string> types;
            std::vector<std::string> counts;
            std::optional<std::size_t> width;
            std::size_t height = 1;
            std::optional<std::size_t> points;
            std::string data;
            std::uintmax_t data_offset = 0;  ///< where the point data begins [bytes]
            std::uintmax_t file_size = 0;    ///< [bytes]
        };

        constexpr std::uintmax_t kMaxPointBytes = 1 << 16;  ///< one point's fields [bytes]; real sweeps use < 64

        [[noreturn]] void failCorrupt(const std::string &path, const std::string &why)
        {
            throw InputError(path + ": corrupt PCD sweep: " + why);
        }

        std::vector<std::string> wordsAfterKeyword(std::istringstream &line)
        {
            std::vector<std::string> words;
            std::string word;
            while (line >> word)
                words.push_back(word);
            return words;
        }

        std::size_t parseCount(const std::string &path, const std::string &keyword, const std::vector<std::string> &words)
        {
            if (words.size() != 1 || words[0].empty() ||
                !std::all_of(words[0].begin(), words[0].end(), [](unsigned char c) { return std::isdigit(c) != 0; }))
                failCorrupt(path, keyword + " must be one non-negative integer");
            if (words[0].size() > 12)
                failCorrupt(path, keyword + " " + words[0] + " is more than the limit of " +
                                      std::to_string(limits::kMaxPointsPerSweep) + " points (limits::kMaxPointsPerSweep)");
            return static_cast<std::size_t>(std::stoull(words[0]));
        }

        void storeHeaderLine(const std::string &path, const std::string &keyword, const std::vector<std::string> &words,
                             PcdHeader &header)
        {
            if (keyword == "FIELDS")
                header.fields = words;
            else if (keyword == "SIZE")
                header.sizes = words;
            else if (keyword == "TYPE")
                header.types = words;
            else if (keyword == "COUNT")
                header.counts = words;
            else if (keyword == "WIDTH")
                header.width = parseCount(path, keyword, words);
            else if (keyword == "HEIGHT")
                header.height = parseCount(path, keyword, words);
            else if (keyword == "POINTS")
                header.points = parseCount(path, keyword, words);
            else if (keyword == "DATA")
                header.data = words.empty() ? "" : words[0];
        }

        /// PCL matches header keywords by their first letters and crashes on some lines it half-recognises (a fuzz
        /// finding: "WI.7"), so a header is read only when every line is one of PCD v0.7's keywords, each once.
        void requireKnownKeyword(const std::string &path, const std::string &keyword, std::set<std::string> &seen)
        {
            static constexpr std::array<const char *, 10> kKeywords = {
                "VERSION", "FIELDS", "SIZE", "TYPE", "COUNT", "WIDTH", "HEIGHT", "VIEWPOINT", "POINTS", "DATA"};
            if (std::find_if(kKeywords.begin(), kKeywords.end(), [&](const char *k) { return keyword == k; }) ==
                kKeywords.end())
                failCorrupt(path, "unknown header line '" + keyword.substr(0, 40) +
                                      "' (PCD v0.7: VERSION, FIELDS, SIZE, TYPE, COUNT, WIDTH, HEIGHT, VIEWPOINT, "
                                      "POINTS, DATA)");
            if (!seen.insert(keyword).second)
                failCorrupt(path, "its header has " + keyword + " twice");
        }

        PcdHeader readHeaderLines(const std::string &path)
        {
            std::error_code error;
            if (!std::filesystem::is_regular_file(path, error))
                throw InputError(path + ": missing sweep file");
            std::ifstream in(path, std::ios::binary);
            if (!in)
                throw InputError(path + ": cannot read the sweep file");
            PcdHeader header;
            std::set<std::string> seen;
            std::string text;
            for (std::size_t line = 0; line < kMaxHeaderLines && std::getline(in, text); ++line)
            {
                if (text.empty())
                    continue;
                // PCL splits header lines on other bytes than std::istream does and misreads, then crashes on, lines
                // that start with white space or hold control bytes (fuzz findings: a lone carriage return, vertical
                // tabs before a comment, form feeds before "x"). So a header line holds printable ASCII, spaces and
                // tabs only (a carriage return at its end), and starts with its keyword or '#'.
                const auto printable = [](unsigned char c) { return c == ' ' || c == '\t' || (c >= 0x21 && c <= 0x7e); };
                const auto end = text.back() == '\r' ? text.end() - 1 : text.end();
                if (!std::all_of(text.begin(), end, printable))
                    failCorrupt(path, "header line " + std::to_string(line + 1) + " holds a byte other than "
                                      "printable ASCII, space or tab");
                if (text[0] == ' ' || text[0] == '\t' || text[0] == '\r')
                    failCorrupt(path, "header line " + std::to_string(line + 1) + " starts with white space");
                std::istringstream words(text);
                std::string keyword;
                if (!(words >> keyword) || keyword[0] == '#')
                    continue;
                requireKnownKeyword(path, keyword, seen);
                storeHeaderLine(path, keyword, wordsAfterKeyword(words), header);
                if (keyword == "DATA")
                {
                    header.data_offset = static_cast<std::uintmax_t>(in.tellg());
                    header.file_size = std::filesystem::file_size(path, error);
                    return header;
                }
            }
            failCorrupt(path, "no DATA line in its header");
        }

        void checkFieldDescriptions(const std::string &path, PcdHeader &header)
        {
            const std::size_t n = header.fields.size();
            if (n == 0)
                failCorrupt(path, "no FIELDS in its header");
            if (header.counts.empty())
                header.counts.assign(n, "1");
            if (header.sizes.size() != n || header.types.size() != n || header.counts.size() != n)
                failCorrupt(path, "FIELDS, SIZE, TYPE and COUNT differ in length");
            for (std::size_t i = 0; i < n; ++i)
            {
                const std::string &size = header.sizes[i];
                const std::string &type = header.types[i];
                const bool valid_size = size == "1" || size == "2" || size == "4" || size == "8";
                const bool valid_type = type == "I" || type == "U" || (type == "F" && (size == "4" || size == "8"));
                if (!valid_size || !valid_type)
                    failCorrupt(path, "field '" + header.fields[i] + "' has SIZE " + size + " and TYPE " + type);
                const std::string &count = header.counts[i];
                if (count.empty() || count.size() > 6 || count.find_first_not_of("0123456789") != std::string::npos ||
                    std::stoul(count) == 0)
                    failCorrupt(path, "field '" + header.fields[i] + "' has COUNT '" + count +
                                          "' (a positive integer below 10^6 expected)");
            }
            for (const char *required : {"x", "y", "z"})
                if (std::find(header.fields.begin(), header.fields.end(), required) == header.fields.end())
                    throw InputError(path + ": PCD sweep has no field '" + std::string(required) +
                                     "' (x, y and z are required)");
        }

        /// The header's promise against the file's size, before PCL allocates for the declared points: a binary
        /// body holds every point's bytes, an ascii one at least one byte per value, a compressed one declares
        /// the uncompressed size of exactly those bytes.
        void requireDataForDeclaredPoints(const std::string &path, const PcdHeader &header)
        {
            std::uintmax_t point_bytes = 0;
            std::uintmax_t values = 0;
            for (std::size_t i = 0; i < header.fields.size(); ++i)
            {
                const std::uintmax_t count = std::stoul(header.counts[i]);
                point_bytes += std::stoul(header.sizes[i]) * count;
                values += count;
                if (point_bytes > kMaxPointBytes)
                    failCorrupt(path, "its fields make a point of more than " + std::to_string(kMaxPointBytes) + " bytes");
            }
            const std::uintmax_t points = *header.points;
            const std::uintmax_t body = header.file_size > header.data_offset ? header.file_size - header.data_offset : 0;
            const auto fail = [&](std::uintmax_t needed) {
                failCorrupt(path, "its header declares " + std::to_string(points) + " points (" + std::to_string(needed) +
                                      " bytes of " + header.data + " data), the file holds " + std::to_string(body) +
                                      " bytes after the header");
            };
            if (header.data == "binary" && body < points * point_bytes)
                fail(points * point_bytes);
            if (header.data == "ascii" && body < points * values)
                fail(points * values);
            if (header.data == "binary_compressed")
            {
                std::ifstream in(path, std::ios::binary);
                in.seekg(static_cast<std::streamoff>(header.data_offset));
                unsigned char sizes[8] = {};
                if (!in.read(reinterpret_cast<char *>(sizes), sizeof(sizes)))
                    fail(8);
                const auto little = [&](int at) {
                    return std::uint32_t{sizes[at]} | std::uint32_t{sizes[at + 1]} << 8 |
                           std::uint32_t{sizes[at + 2]} << 16 | std::uint32_t{sizes[at + 3]} << 24;
                };
                const std::uintmax_t compressed = little(0);
                const std::uintmax_t uncompressed = little(4);
                if (uncompressed != points * point_bytes)
                    failCorrupt(path, "its compressed data unpacks to " + std::to_string(uncompressed) +
                                          " bytes, the header's " + std::to_string(points) + " points need " +
                                          std::to_string(points * point_bytes));
                if (body < 8 + compressed)
                    fail(8 + compressed);
            }
        }

        PcdHeader checkedHeader(const std::string &path)
        {
            PcdHeader header = readHeaderLines(path);
            checkFieldDescriptions(path, header);
            if (!header.width)
                failCorrupt(path, "no WIDTH in its header");
            const auto limit = static_cast<std::size_t>(limits::kMaxPointsPerSweep);
            for (const auto &[name, value] : {std::pair{"WIDTH", *header.width}, std::pair{"HEIGHT", header.height}})
                if (value > limit)  // each within the limit, so that their product cannot overflow
                    failCorrupt(path, std::string(name) + " " + std::to_string(value) + " is more than the limit of " +
                                          std::to_string(limit) + " points (limits::kMaxPointsPerSweep)");
            const std::size_t points = *header.width * header.height;
            if (header.points && *header.points != points)
                failCorrupt(path, "POINTS " + std::to_string(*header.points) + " is not WIDTH x HEIGHT = " +
                                      std::to_string(points));
            header.points = points;
            if (header.data != "ascii" && header.data != "binary" && header.data != "binary_compressed")
                failCorrupt(path, "DATA '" + header.data + "' is not ascii, binary or binary_compressed");
            if (points > static_cast<std::size_t>(limits::kMaxPointsPerSweep))
                failCorrupt(path, "WIDTH x HEIGHT = " + std::to_string(points) + " points is more than the limit of " +
                                      std::to_string(limits::kMaxPointsPerSweep) + " points (limits::kMaxPointsPerSweep)");
            requireDataForDeclaredPoints(path, header);
            return header;
        }

        pcl::PCLPointCloud2 readWithPcl(const std::string &path, std::size_t expected_points)
        {
            pcl::PCLPointCloud2 cloud;
            int result = -1;
            try
            {
                result = pcl::PCDReader().read(path, cloud);
            }
            catch (const std::exception &e)
            {
                failCorrupt(path, e.what());
            }
            if (result < 0)
                failCorrupt(path, "PCL cannot read it (truncated, or data not as the header says)");
            const std::size_t points = static_cast<std::size_t>(cloud.width) * cloud.height;
            if (points != expected_points || cloud.data.size() < static_cast<std::size_t>(cloud.row_step) * cloud.height ||
                cloud.row_step < static_cast<std::size_t>(cloud.point_step) * cloud.width)
                failCorrupt(path, "its data does not match its header");
            return cloud;
        }

        const pcl::PCLPointField *findField(const pcl::PCLPointCloud2 &cloud, const std::string &name)
        {
            const auto it = std::find_if(cloud.fields.begin(), cloud.fields.end(),
                                         [&](const pcl::PCLPointField &f) { return f.name == name; });
            return it == cloud.fields.end() ? nullptr : &*it;
        }

        template <typename T>
        double valueAs(const std::uint8_t *bytes)
        {
            T value;
            std::memcpy(&value, bytes, sizeof(T));
            return static_cast<double>(value);
        }

        bool isKnownType(std::uint8_t datatype)
        {
            switch (datatype)
            {
                case pcl::PCLPointField::INT8:
                case pcl::PCLPointField::UINT8:
                case pcl::PCLPointField::INT16:
                case pcl::PCLPointField::UINT16:
                case pcl::PCLPointField::INT32:
                case pcl::PCLPointField::UINT32:
                case pcl::PCLPointField::INT64:
                case pcl::PCLPointField::UINT64:
                case pcl::PCLPointField::FLOAT32:
                case pcl::PCLPointField::FLOAT64: return true;
                default: return false;
            }
        }

        /// One field of every point, as doubles, converted from whatever type the file stores.
        class FieldReader
        {
        public:
            FieldReader(const pcl::PCLPointCloud2 &cloud, const pcl::PCLPointField &field, const std::string &path)
              : cloud_(cloud)
              , field_(field)
            {
                if (!isKnownType(field.datatype))
                    failCorrupt(path, "field '" + field.name + "' has an unsupported type");
                if (field.offset + sizeOfType() > cloud.point_step)
                    failCorrupt(path, "field '" + field.name + "' lies outside the point");
            }

            double at(std::size_t point) const
            {
                const std::size_t row = point / cloud_.width;
                const std::size_t col = point % cloud_.width;
                const std::uint8_t *bytes = &cloud_.data[row * cloud_.row_step + col * cloud_.point_step + field_.offset];
                switch (field_.datatype)
                {
                    case pcl::PCLPointField::INT8: return valueAs<std::int8_t>(bytes);
                    case pcl::PCLPointField::UINT8: return valueAs<std::uint8_t>(bytes);
                    case pcl::PCLPointField::INT16: return valueAs<std::int16_t>(bytes);
                    case pcl::PCLPointField::UINT16: return valueAs<std::uint16_t>(bytes);
                    case pcl::PCLPointField::INT32: return valueAs<std::int32_t>(bytes);
                    case pcl::PCLPointField::UINT32: return valueAs<std::uint32_t>(bytes);
                    case pcl::PCLPointField::INT64: return valueAs<std::int64_t>(bytes);
                    case pcl::PCLPointField::UINT64: return valueAs<std::uint64_t>(bytes);
                    case pcl::PCLPointField::FLOAT32: return valueAs<float>(bytes);
                    default: return valueAs<double>(bytes);  // FLOAT64; the constructor refuses other types
                }
            }

        private:
            std::size_t sizeOfType() const
            {
                return static_cast<std::size_t>(pcl::getFieldSize(field_.datatype));
            }

            const pcl::PCLPointCloud2 &cloud_;
            const pcl::PCLPointField &field_;
        };

        std::optional<FieldReader> optionalField(const pcl::PCLPointCloud2 &cloud, const std::string &name,
                                                 const std::string &path)
        {
            const pcl::PCLPointField *field = findField(cloud, name);
            if (field == nullptr)
                return std::nullopt;
            return FieldReader(cloud, *field, path);
        }

        std::uint16_t ringValue(double value, const std::string &path)
        {
            if (!(value >= 0.0 && value <= std::numeric_limits<std::uint16_t>::max()))
                failCorrupt(path, "ring value " + std::to_string(value) + " is not in [0, 65535]");
            return static_cast<std::uint16_t>(value);
        }

        /// A field the header check found must be in what PCL read too (their tokenisers differ on odd bytes).
        FieldReader requiredField(const pcl::PCLPointCloud2 &cloud, const std::string &name, const std::string &path)
        {
            const pcl::PCLPointField *field = findField(cloud, name);
            if (field == nullptr)
                failCorrupt(path, "PCL read no field '" + name + "' from its header");
            return FieldReader(cloud, *field, path);
        }

        PointCloud toPointCloud(const pcl::PCLPointCloud2 &source, const std::string &path)
        {
            const FieldReader x = requiredField(source, "x", path);
            const FieldReader y = requiredField(source, "y", path);
            const FieldReader z = requiredField(source, "z", path);
            const std::optional<FieldReader> intensity = optionalField(source, "intensity", path);
            const std::optional<FieldReader> ring = optionalField(source, "ring", path);
            const std::optional<FieldReader> t = optionalField(source, "t", path);
            PointCloud cloud;
            cloud.raw_point_count = static_cast<std::size_t>(source.width) * source.height;
            for (std::size_t i = 0; i < cloud.raw_point_count; ++i)
            {
                const Eigen::Vector3d p(x.at(i), y.at(i), z.at(i));
                const Eigen::Vector3f xyz = p.cast<float>();
                if (!xyz.allFinite())
                {
                    ++cloud.skipped_non_finite;
                    continue;
                }
                cloud.xyz.push_back(xyz);
                cloud.source_index.push_back(static_cast<std::uint32_t>(i));
                if (intensity)
                    cloud.intensity.push_back(static_cast<float>(intensity->at(i)));
                if (ring)
                    cloud.ring.push_back(ringValue(ring->at(i), path));
                if (t)
                    cloud.t.push_back(static_cast<float>(t->at(i)));
            }
            return cloud;
        }

        void appendField(pcl::PCLPointCloud2 &cloud, const std::string &name, std::uint8_t datatype)
        {
            pcl::PCLPointField field;
            field.name = name;
            field.offset = cloud.point_step;
            field.datatype = datatype;
            field.count = 1;
            cloud.fields.push_back(field);
            cloud.point_step += static_cast<std::uint32_t>(pcl::getFieldSize(datatype));
        }

        template <typename T>
        void putValue(pcl::PCLPointCloud2 &cloud, std::size_t point, const std::string &name, T value)
        {
            const pcl::PCLPointField *field = findField(cloud, name);
            std::memcpy(&cloud.data[point * cloud.point_step + field->offset], &value, sizeof(T));
        }

        pcl::PCLPointCloud2 toPclCloud(const PointCloud &cloud)
        {
            pcl::PCLPointCloud2 out;
            for (const char *name : {"x", "y", "z"})
                appendField(out, name, pcl::PCLPointField::FLOAT32);
            if (!cloud.intensity.empty())
                appendField(out, "intensity", pcl::PCLPointField::FLOAT32);
            if (!cloud.ring.empty())
                appendField(out, "ring", pcl::PCLPointField::UINT16);
            if (!cloud.t.empty())
                appendField(out, "t", pcl::PCLPointField::FLOAT32);
            out.width = static_cast<std::uint32_t>(cloud.size());
            out.height = 1;
            out.is_dense = true;
            out.row_step = out.point_step * out.width;
            out.data.assign(static_cast<std::size_t>(out.row_step), 0);
            for (std::size_t i = 0; i < cloud.size(); ++i)
            {
                putValue(out, i, "x", cloud.xyz[i].x());
                putValue(out, i, "y", cloud.xyz[i].y());
                putValue(out, i, "z", cloud.xyz[i].z());
                if (!cloud.intensity.empty())
                    putValue(out, i, "intensity", cloud.intensity[i]);
                if (!cloud.ring.empty())
                    putValue(out, i, "ring", cloud.ring[i]);
                if (!cloud.t.empty())
                    putValue(out, i, "t", cloud.t[i]);
            }
            return out;
        }
    }  // namespace

    std::size_t pcdPointCount(const std::string &path)
    {
        return *checkedHeader(path).points;
    }

    PointCloud readPcd(const std::string &path)
    {
        const PcdHeader header = checkedHeader(path);
        return toPointCloud(readWithPcl(path, *header.points), path);
    }

    void writePcdBinary(const std::string &temp_path, const std::string &target, const PointCloud &cloud)
    {
        if (cloud.size() > std::numeric_limits<std::uint32_t>::max())
            throw InputError(target + ": too many points for a PCD file");
        int result = -1;
        try
        {
            result = pcl::PCDWriter().writeBinary(temp_path, toPclCloud(cloud));
        }
        catch (const std::exception &e)
        {
            throw InputError(target + ": cannot write the PCD sweep: " + e.what());
        }
        if (result < 0)
            throw InputError(target + ": cannot write the PCD sweep");
    }
}  // namespace trav::drive::detail
