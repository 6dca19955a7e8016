#pragma once
/// \file
/// \brief The limits trav checks before it allocates for an input, in one place (docs/RELIABILITY.md lists
/// them with where each is checked), and the checks every file reader shares: a regular file, and an image
/// whose header declares no more pixels than the limit (read before the image is decoded).
///
/// Header only and standard C++ only: the learning module, which builds on its own, uses it too.

#include "trav/core/Error.h"

#include <array>
#include <cctype>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>

namespace trav
{
    namespace limits
    {
        /// Cells of one grid (a map, a cost map): 2^26 = 8192 x 8192. A planning map needs ~40 bytes a cell
        /// (layers, state costs, distance transform, Hybrid-A*'s heuristic), so this bounds it at ~2.5 GiB.
        inline constexpr std::int64_t kMaxGridCells = std::int64_t{1} << 26;
        /// A grid's extent along x or y [m]: 1000 km. Beyond it OMPL's sampling bounds lose their meaning.
        inline constexpr double kMaxGridExtent = 1.0e6;
        /// A grid origin's distance from 0 along x or y [m]: 10^7 m (UTM northings fit); at 10^15 m a double
        /// no longer resolves a 5 cm cell.
        inline constexpr double kMaxGridCoordinate = 1.0e7;
        /// Pixels of an image read from a file (map images, camera images, BEV and label images): as many as
        /// the cells of a grid; 4-channel 16-bit at the limit decodes to 512 MiB.
        inline constexpr std::int64_t kMaxImagePixels = kMaxGridCells;
        /// Points of one LiDAR sweep: 10^7 (a 128-beam sensor gives ~2.6 x 10^5 a sweep); ~400 MiB as
        /// the file's point data plus trav's copy.
        inline constexpr std::int64_t kMaxPointsPerSweep = 10'000'000;
        /// Bytes of one sweep's point data as its header declares it, uncompressed: 1 GiB (10^7 points of
        /// ~100 bytes; a real sweep of 2.6 x 10^5 points of 4-8 fields is ~10 MiB).
        inline constexpr std::int64_t kMaxSweepDataBytes = std::int64_t{1} << 30;
        /// Bytes of a text file trav parses whole (YAML, JSON): 64 MiB; trav's own are kilobytes.
        inline constexpr std::int64_t kMaxTextFileBytes = std::int64_t{64} << 20;
        /// Nesting of collections in a YAML or JSON file: the parsers recurse per level.
        inline constexpr int kMaxNestingDepth = 64;
        /// Nodes of a YAML document with its aliases expanded ("billion laughs" stays small on disk).
        inline constexpr std::int64_t kMaxYamlNodes = 1'000'000;
    }  // namespace limits

    /// \brief Throws InputError naming \p what unless \p path is an existing regular file (not a folder, a
    /// device or a dangling link).
    inline void requireRegularFile(const std::string &path, const std::string &what)
    {
        std::error_code error;
        const std::filesystem::file_status status = std::filesystem::status(path, error);
        if (!std::filesystem::exists(status))
            throw InputError(what + ": file does not exist");
        if (!std::filesystem::is_regular_file(status))
            throw InputError(what + ": not a regular file" +
                             (std::filesystem::is_directory(status) ? std::string(" (a folder)") : std::string()));
    }

    /// Width and height of an image [pixels], as its file's header declares them.
    struct ImageSize
    {
        std::int64_t width = 0;
        std::int64_t height = 0;
    };

    namespace detail
    {
        inline std::uint32_t bigEndian(const unsigned char *bytes, int count)
        {
            std::uint32_t value = 0;
            for (int i = 0; i < count; ++i)
                value = (value << 8) | bytes[i];
            return value;
        }

        inline std::uint32_t littleEndian(const unsigned char *bytes, int count)
        {
            std::uint32_t value = 0;
            for (int i = count - 1; i >= 0; --i)
                value = (value << 8) | bytes[i];
            return value;
        }

        /// PNG: the IHDR chunk follows the 8-byte signature.
        inline std::optional<ImageSize> pngSize(std::istream &in)
        {
            std::array<unsigned char, 24> header{};
            if (!in.read(reinterpret_cast<char *>(header.data()), header.size()))
                return std::nullopt;
            if (header[12] != 'I' || header[13] != 'H' || header[14] != 'D' || header[15] != 'R')
                return std::nullopt;
            return ImageSize{bigEndian(&header[16], 4), bigEndian(&header[20], 4)};
        }

        /// JPEG: the first start-of-frame segment (SOF0-SOF15 but DHT, JPG and DAC) holds the size.
        inline std::optional<ImageSize> jpegSize(std::istream &in)
        {
            in.seekg(2);
            unsigned char bytes[7];
            while (in.read(reinterpret_cast<char *>(bytes), 2))
            {
                if (bytes[0] != 0xFF)
                    return std::nullopt;
                unsigned char marker = bytes[1];
                while (marker == 0xFF && in.read(reinterpret_cast<char *>(&marker), 1))
                {
                }
                if (marker == 0xD8 || marker == 0x01 || (marker >= 0xD0 && marker <= 0xD7))
                    continue;  // segments without a length
                if (marker == 0xD9 || marker == 0xDA)
                    return std::nullopt;  // end of image or start of scan before any frame header
                if (!in.read(reinterpret_cast<char *>(bytes), 2))
                    return std::nullopt;
                const std::uint32_t length = bigEndian(bytes, 2);
                if (length < 2)
                    return std::nullopt;
                const bool frame_header = marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 &&
                                          marker != 0xCC;
                if (frame_header)
                {
                    if (length < 7 || !in.read(reinterpret_cast<char *>(bytes), 5))
                        return std::nullopt;
                    return ImageSize{bigEndian(&bytes[3], 2), bigEndian(&bytes[1], 2)};
                }
                in.seekg(length - 2, std::ios::cur);
            }
            return std::nullopt;
        }

        /// Netpbm (P1-P6): magic, width, height as whitespace-separated tokens, '#' comments between them.
        inline std::optional<ImageSize> netpbmSize(std::istream &in)
        {
            in.seekg(2);
            const auto token = [&in]() {
                std::string text;
                char c = 0;
                while (in.get(c) && text.size() < 32)
                {
                    if (c == '#' && text.empty())
                    {
                        std::string comment;
                        std::getline(in, comment);
                        continue;
                    }
                    if (std::isspace(static_cast<unsigned char>(c)) != 0)
                    {
                        if (text.empty())
                            continue;
                        break;
                    }
                    text += c;
                }
                return text;
            };
            const auto number = [](const std::string &text) -> std::optional<std::int64_t> {
                if (text.empty() || text.size() > 18 || text.find_first_not_of("0123456789") != std::string::npos)
                    return std::nullopt;
                return std::strtoll(text.c_str(), nullptr, 10);
            };
            const std::optional<std::int64_t> width = number(token());
            const std::optional<std::int64_t> height = number(token());
            if (!width || !height)
                return std::nullopt;
            return ImageSize{*width, *height};
        }

        /// BMP: the DIB header after the 14-byte file header (BITMAPCOREHEADER: 16-bit sizes, others 32-bit).
        inline std::optional<ImageSize> bmpSize(std::istream &in)
        {
            std::array<unsigned char, 26> header{};
            if (!in.read(reinterpret_cast<char *>(header.data()), header.size()))
                return std::nullopt;
            if (littleEndian(&header[14], 4) == 12)
                return ImageSize{littleEndian(&header[18], 2), littleEndian(&header[20], 2)};
            const auto height = static_cast<std::int32_t>(littleEndian(&header[22], 4));
            return ImageSize{static_cast<std::int32_t>(littleEndian(&header[18], 4)),
                             height < 0 ? -static_cast<std::int64_t>(height) : height};
        }

        /// TIFF: the ImageWidth (256) and ImageLength (257) tags of the first image file directory.
        inline std::optional<ImageSize> tiffSize(std::istream &in, bool little)
        {
            const auto read = [&](int count) -> std::optional<std::uint32_t> {
                unsigned char bytes[4];
                if (!in.read(reinterpret_cast<char *>(bytes), count))
                    return std::nullopt;
                return little ? littleEndian(bytes, count) : bigEndian(bytes, count);
            };
            in.seekg(4);
            const std::optional<std::uint32_t> directory = read(4);
            if (!directory)
                return std::nullopt;
            in.seekg(*directory);
            const std::optional<std::uint32_t> entries = read(2);
            if (!entries)
                return std::nullopt;
            std::optional<std::int64_t> width;
            std::optional<std::int64_t> height;
            for (std::uint32_t entry = 0; entry < *entries && (!width || !height); ++entry)
            {
                const std::optional<std::uint32_t> tag = read(2);
                const std::optional<std::uint32_t> type = read(2);
                const std::optional<std::uint32_t> count = read(4);
                if (!tag || !type || !count)
                    return std::nullopt;
                // A SHORT value sits in the first two bytes of the 4-byte value field, a LONG fills it.
                const std::optional<std::uint32_t> value = *type == 3 ? read(2) : read(4);
                if (!value)
                    return std::nullopt;
                if (*type == 3)
                    read(2);
                if (*type != 3 && *type != 4)
                    continue;
                if (*tag == 256)
                    width = *value;
                else if (*tag == 257)
                    height = *value;
            }
            if (!width || !height)
                return std::nullopt;
            return ImageSize{*width, *height};
        }
    }  // namespace detail

    /// \brief The size an image file's header declares, read without decoding the image: PNG, JPEG, TIFF, BMP
    /// and netpbm (PBM / PGM / PPM). std::nullopt for another format or a header too short to say.
    inline std::optional<ImageSize> imageSizeFromHeader(const std::string &path)
    {
        std::ifstream in(path, std::ios::binary);
        std::array<unsigned char, 4> magic{};
        if (!in.read(reinterpret_cast<char *>(magic.data()), magic.size()))
            return std::nullopt;
        in.seekg(0);
        if (magic[0] == 0x89 && magic[1] == 'P' && magic[2] == 'N' && magic[3] == 'G')
            return detail::pngSize(in);
        if (magic[0] == 0xFF && magic[1] == 0xD8)
            return detail::jpegSize(in);
        if (magic[0] == 'P' && magic[1] >= '1' && magic[1] <= '6')
            return detail::netpbmSize(in);
        if (magic[0] == 'B' && magic[1] == 'M')
            return detail::bmpSize(in);
        if (magic[0] == 'I' && magic[1] == 'I' && magic[2] == 42 && magic[3] == 0)
            return detail::tiffSize(in, true);
        if (magic[0] == 'M' && magic[1] == 'M' && magic[2] == 0 && magic[3] == 42)
            return detail::tiffSize(in, false);
        return std::nullopt;
    }

    /// \brief Throws InputError naming \p what unless \p path is a regular file holding a PNG, JPEG, TIFF, BMP
    /// or netpbm image whose header declares a positive size of at most limits::kMaxImagePixels pixels, and
    /// returns that size. Call it before decoding: a 440 KB PNG can declare 20000 x 20000 pixels.
    inline ImageSize requireImageWithinLimits(const std::string &path, const std::string &what)
    {
        requireRegularFile(path, what);
        const std::optional<ImageSize> size = imageSizeFromHeader(path);
        if (!size)
            throw InputError(what + ": not a PNG, JPEG, TIFF, BMP or PGM / PPM image, or its header is cut short "
                                    "(the formats whose size trav checks before decoding)");
        if (size->width <= 0 || size->height <= 0)
            throw InputError(what + ": its header declares an empty image (" + std::to_string(size->width) + " x " +
                             std::to_string(size->height) + " pixels)");
        // Each side first, so that the product cannot overflow (a netpbm header may declare 18 digits).
        if (size->width > limits::kMaxImagePixels || size->height > limits::kMaxImagePixels ||
            size->width * size->height > limits::kMaxImagePixels)
            throw InputError(what + ": its header declares " + std::to_string(size->width) + " x " +
                             std::to_string(size->height) + " pixels, more than the limit of " +
                             std::to_string(limits::kMaxImagePixels) + " pixels (limits::kMaxImagePixels)");
        return *size;
    }
}  // namespace trav
