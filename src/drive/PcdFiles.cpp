// trav's own PCD v0.7 reader (ascii, binary, binary_compressed). Sweeps come from robots and other tools, so
// they are untrusted input: PCL's PCDReader crashed on five kinds of malformed headers that the fuzzer found
// (docs/RELIABILITY.md), and here every byte is bounds-checked against the header, which is checked first.
#include "SweepFiles.h"

#include "trav/core/Error.h"
#include "trav/core/InputLimits.h"

#include <algorithm>
#include <charconv>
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

        /// What a PCD header declares, as read from it.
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

        /// Every header line is one of PCD v0.7's keywords, each once (PCL matched keywords by their first letters
        /// and crashed on lines it half-recognised, a fuzz finding: "WI.7"; other tools do other things).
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
                // Tools split header lines on different bytes (PCL misread, then crashed on, lines that start with
                // white space or hold control bytes: a lone carriage return, vertical tabs before a comment, form
                // feeds before "x"). So a header line holds printable ASCII, spaces and tabs only (a carriage return
                // at its end), and starts with its keyword or '#': read the same way by every tool.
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
                    header.file_size = std::filesystem::file_size(path, error);
                    const std::streamoff offset = in.tellg();  // -1 when the DATA line ends the file
                    header.data_offset = offset < 0 ? header.file_size
                                                    : std::min<std::uintmax_t>(static_cast<std::uintmax_t>(offset),
                                                                               header.file_size);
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

        /// The header's promise against the file's size, before anything is allocated for the declared points: a binary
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
            if (points * point_bytes > static_cast<std::uintmax_t>(limits::kMaxSweepDataBytes))
                failCorrupt(path, "its " + std::to_string(points) + " points of " + std::to_string(point_bytes) +
                                      " bytes are more than the limit of " +
                                      std::to_string(limits::kMaxSweepDataBytes) + " bytes (limits::kMaxSweepDataBytes)");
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
                // LZF packs at most 264 bytes into a 3-byte back reference: a larger ratio is no LZF stream, only a
                // request to allocate (checked before anything is).
                if (uncompressed > 88 * compressed)
                    failCorrupt(path, "its compressed data claims to unpack " + std::to_string(compressed) + " bytes to " +
                                          std::to_string(uncompressed) + ", more than LZF can (88 x)");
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

        /// One field of a point as the header lays it out: PCD stores a point's fields in FIELDS order, each
        /// `count` values of `size` bytes, with no padding between them.
        struct FieldLayout
        {
            std::string name;
            char type = 'F';          ///< 'F' floating point, 'I' signed, 'U' unsigned integer
            std::size_t size = 4;     ///< one value [bytes]
            std::size_t count = 1;    ///< values of the field in one point
            std::size_t offset = 0;   ///< of its first value in the point [bytes]
        };

        std::vector<FieldLayout> layoutOf(const PcdHeader &header, std::size_t &point_step)
        {
            std::vector<FieldLayout> layout;
            point_step = 0;
            for (std::size_t i = 0; i < header.fields.size(); ++i)
            {
                FieldLayout field;
                field.name = header.fields[i];
                field.type = header.types[i][0];
                field.size = std::stoul(header.sizes[i]);
                field.count = std::stoul(header.counts[i]);
                field.offset = point_step;
                point_step += field.size * field.count;
                layout.push_back(field);
            }
            return layout;
        }

        /// The point data, unpacked: point after point (ascii, binary) or field after field (binary_compressed).
        struct PcdBody
        {
            std::vector<FieldLayout> layout;
            std::size_t point_step = 0;  ///< one point's fields [bytes]
            std::size_t points = 0;
            bool by_field = false;  ///< every point's first field, then every point's second, ...
            std::vector<std::uint8_t> bytes;

            /// Where field \p field of point \p point begins in `bytes`.
            const std::uint8_t *valueOf(const FieldLayout &field, std::size_t point) const
            {
                const std::size_t field_bytes = field.size * field.count;
                return by_field ? &bytes[field.offset * points + point * field_bytes]
                                : &bytes[point * point_step + field.offset];
            }
        };

        std::vector<std::uint8_t> readBodyBytes(const std::string &path, const PcdHeader &header)
        {
            std::ifstream in(path, std::ios::binary);
            in.seekg(static_cast<std::streamoff>(header.data_offset));
            const std::uintmax_t size = header.file_size - header.data_offset;  // >= what the header needs: checked
            std::vector<std::uint8_t> bytes(static_cast<std::size_t>(size));
            if (!in.read(reinterpret_cast<char *>(bytes.data()), static_cast<std::streamsize>(size)))
                failCorrupt(path, "cannot read its point data");
            return bytes;
        }

        /// LZF (liblzf's format, what PCL's binary_compressed uses): literal runs and back references, every one
        /// bounds-checked. \returns false when the stream is malformed or does not unpack to exactly `out`'s size.
        bool lzfDecompress(const std::uint8_t *in, std::size_t in_size, std::vector<std::uint8_t> &out)
        {
            std::size_t ip = 0;
            std::size_t op = 0;
            while (ip < in_size)
            {
                const std::size_t control = in[ip++];
                if (control < 32)  // a literal run of control + 1 bytes
                {
                    const std::size_t run = control + 1;
                    if (run > in_size - ip || run > out.size() - op)
                        return false;
                    std::memcpy(out.data() + op, in + ip, run);
                    ip += run;
                    op += run;
                    continue;
                }
                std::size_t length = control >> 5;  // a back reference of length + 2 bytes
                if (ip >= in_size)
                    return false;
                if (length == 7)
                {
                    length += in[ip++];
                    if (ip >= in_size)
                        return false;
                }
                const std::size_t distance = ((control & 0x1f) << 8) + in[ip++] + 1;
                length += 2;
                if (distance > op || length > out.size() - op)
                    return false;
                for (std::size_t k = 0; k < length; ++k, ++op)  // byte by byte: source and target may overlap
                    out[op] = out[op - distance];
            }
            return op == out.size();
        }

        /// binary_compressed: the compressed and uncompressed sizes, then LZF data that unpacks to the fields one
        /// after the other (every point's x, then every point's y, ...).
        std::vector<std::uint8_t> decompressBody(const std::string &path, const PcdBody &body,
                                                 const std::vector<std::uint8_t> &file_body)
        {
            const auto little = [&](std::size_t at) {
                return std::uint32_t{file_body[at]} | std::uint32_t{file_body[at + 1]} << 8 |
                       std::uint32_t{file_body[at + 2]} << 16 | std::uint32_t{file_body[at + 3]} << 24;
            };
            const std::size_t compressed = little(0);  // both sizes checked against the header and file
            std::vector<std::uint8_t> by_field(body.points * body.point_step);
            if (!lzfDecompress(file_body.data() + 8, compressed, by_field))
                failCorrupt(path, "its compressed point data is malformed (LZF)");
            return by_field;
        }

        template <typename T>
        bool parseAs(std::string_view text, std::uint8_t *target)
        {
            T value{};
            const char *end = text.data() + text.size();
            std::from_chars_result result{};
            if constexpr (std::is_floating_point_v<T>)
                result = std::from_chars(text.data(), end, value, std::chars_format::general);
            else
                result = std::from_chars(text.data(), end, value);
            if (result.ec != std::errc() || result.ptr != end)
                return false;
            std::memcpy(target, &value, sizeof(T));
            return true;
        }

        /// Calls `visit(T{})` with the C++ type of the field's values (TYPE F / I / U and SIZE, both checked by
        /// checkFieldDescriptions()): the one place that maps PCD's types to C++ ones.
        template <typename Visit>
        auto visitValueType(const FieldLayout &field, Visit &&visit)
        {
            if (field.type == 'F')
                return field.size == 4 ? visit(float{}) : visit(double{});
            const bool is_signed = field.type == 'I';
            switch (field.size)
            {
                case 1: return is_signed ? visit(std::int8_t{}) : visit(std::uint8_t{});
                case 2: return is_signed ? visit(std::int16_t{}) : visit(std::uint16_t{});
                case 4: return is_signed ? visit(std::int32_t{}) : visit(std::uint32_t{});
                default: return is_signed ? visit(std::int64_t{}) : visit(std::uint64_t{});
            }
        }

        /// One ascii value as its field's type, into the point's bytes. Floats accept nan and inf (as PCL writes
        /// them); integers must be in their type's range.
        bool parseValue(std::string_view text, const FieldLayout &field, std::uint8_t *target)
        {
            if (!text.empty() && text.front() == '+')  // from_chars takes no '+'; other tools write one
                text.remove_prefix(1);
            return visitValueType(field, [&](auto type) { return parseAs<decltype(type)>(text, target); });
        }

        /// ascii: one point a line, its values separated by spaces or tabs (empty lines skipped, a carriage return
        /// at the end allowed); exactly the header's number of values a line.
        std::vector<std::uint8_t> parseAsciiBody(const std::string &path, const PcdBody &body,
                                                 const std::vector<std::uint8_t> &file_body)
        {
            std::vector<std::uint8_t> bytes(body.points * body.point_step);
            const std::string_view text(reinterpret_cast<const char *>(file_body.data()), file_body.size());
            std::size_t values_per_point = 0;
            for (const FieldLayout &field : body.layout)
                values_per_point += field.count;
            std::size_t at = 0;
            std::size_t line_number = 0;
            for (std::size_t point = 0; point < body.points;)
            {
                if (at >= text.size())
                    failCorrupt(path, "its ascii data holds " + std::to_string(point) + " points, the header declares " +
                                          std::to_string(body.points));
                const std::size_t line_end = std::min(text.find('\n', at), text.size());
                std::string_view line = text.substr(at, line_end - at);
                at = line_end + 1;
                ++line_number;
                if (!line.empty() && line.back() == '\r')
                    line.remove_suffix(1);
                const auto blank = [](char c) { return c == ' ' || c == '\t'; };
                const auto next_token = [&](std::size_t from) {
                    while (from < line.size() && blank(line[from]))
                        ++from;
                    return from;
                };
                std::size_t pos = next_token(0);
                if (pos == line.size())
                    continue;
                const auto where = [&] {  // built only for an error: this loop runs once a point
                    return "data line " + std::to_string(line_number) + " (point " + std::to_string(point) + ")";
                };
                std::uint8_t *point_bytes = &bytes[point * body.point_step];
                for (const FieldLayout &field : body.layout)
                    for (std::size_t k = 0; k < field.count; ++k)
                    {
                        if (pos == line.size())
                            failCorrupt(path, where() + " has fewer values than its fields declare (" +
                                                  std::to_string(values_per_point) + ")");
                        std::size_t end = pos;
                        while (end < line.size() && !blank(line[end]))
                            ++end;
                        const std::string_view token = line.substr(pos, end - pos);
                        if (!parseValue(token, field, point_bytes + field.offset + k * field.size))
                            failCorrupt(path, where() + ": '" + std::string(token.substr(0, 40)) + "' is not a value of " +
                                                  "field '" + field.name + "' (TYPE " + field.type + ", SIZE " +
                                                  std::to_string(field.size) + ")");
                        pos = next_token(end);
                    }
                if (pos != line.size())
                    failCorrupt(path, where() + " has more values than its fields declare (" +
                                          std::to_string(values_per_point) + ")");
                ++point;
            }
            return bytes;
        }

        PcdBody readBody(const std::string &path, const PcdHeader &header)
        {
            PcdBody body;
            body.layout = layoutOf(header, body.point_step);
            body.points = *header.points;
            std::vector<std::uint8_t> file_body = readBodyBytes(path, header);
            if (header.data == "binary")
            {
                file_body.resize(body.points * body.point_step);  // a binary body may have bytes after the points
                body.bytes = std::move(file_body);
            }
            else if (header.data == "binary_compressed")
            {
                body.bytes = decompressBody(path, body, file_body);
                body.by_field = true;
            }
            else
                body.bytes = parseAsciiBody(path, body, file_body);
            return body;
        }

        template <typename T>
        double valueAs(const std::uint8_t *bytes)
        {
            T value;
            std::memcpy(&value, bytes, sizeof(T));
            return static_cast<double>(value);
        }

        /// The first value of one field of every point, as doubles, converted from the type the file stores.
        class FieldReader
        {
        public:
            FieldReader(const PcdBody &body, const FieldLayout &field)
              : body_(body)
              , field_(field)
            {
            }

            double at(std::size_t point) const
            {
                const std::uint8_t *bytes = body_.valueOf(field_, point);
                return visitValueType(field_, [bytes](auto type) { return valueAs<decltype(type)>(bytes); });
            }

        private:
            const PcdBody &body_;
            const FieldLayout &field_;
        };

        std::optional<FieldReader> optionalField(const PcdBody &body, const std::string &name)
        {
            const auto it = std::find_if(body.layout.begin(), body.layout.end(),
                                         [&](const FieldLayout &f) { return f.name == name; });
            if (it == body.layout.end())
                return std::nullopt;
            return FieldReader(body, *it);
        }

        std::uint16_t ringValue(double value, const std::string &path)
        {
            if (!(value >= 0.0 && value <= std::numeric_limits<std::uint16_t>::max()))
                failCorrupt(path, "ring value " + std::to_string(value) + " is not in [0, 65535]");
            return static_cast<std::uint16_t>(value);
        }

        PointCloud toPointCloud(const PcdBody &body, const std::string &path)
        {
            const FieldReader x = *optionalField(body, "x");  // x y z: required by checkFieldDescriptions()
            const FieldReader y = *optionalField(body, "y");
            const FieldReader z = *optionalField(body, "z");
            const std::optional<FieldReader> intensity = optionalField(body, "intensity");
            const std::optional<FieldReader> ring = optionalField(body, "ring");
            const std::optional<FieldReader> t = optionalField(body, "t");
            PointCloud cloud;
            cloud.raw_point_count = body.points;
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
    }  // namespace

    std::size_t pcdPointCount(const std::string &path)
    {
        return *checkedHeader(path).points;
    }

    PointCloud readPcd(const std::string &path)
    {
        const PcdHeader header = checkedHeader(path);
        return toPointCloud(readBody(path, header), path);
    }
}  // namespace trav::drive::detail
