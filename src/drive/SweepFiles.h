#pragma once
/// \file
/// \brief Internal helpers of trav::drive: reading and writing sweep files (KITTI .bin, PCD).

#include "trav/drive/PointCloud.h"

#include <cstddef>
#include <optional>
#include <string>

namespace trav::drive::detail
{
    /// \brief The sweep file formats, by extension.
    enum class SweepKind
    {
        KittiBin,  ///< ".bin"
        Pcd        ///< ".pcd"
    };

    /// \brief The kind of a sweep file by its extension, or std::nullopt for another one.
    std::optional<SweepKind> sweepKindOf(const std::string &path);

    /// \brief Reads a sweep of either kind. \throws InputError naming the file.
    PointCloud readSweepFile(const std::string &path);
    /// \brief The number of points (finite or not) in a sweep file. \throws InputError naming the file.
    std::size_t sweepFilePointCount(const std::string &path);

    /// \brief Reads a KITTI .bin (float32 x y z intensity); NaN / inf positions skipped.
    /// \throws InputError naming the file when missing, unreadable, or not a multiple of 16 bytes.
    PointCloud readKittiBin(const std::string &path);
    /// \brief The point count of a KITTI .bin from its size. \throws like readKittiBin().
    std::size_t kittiBinPointCount(const std::string &path);
    /// \brief Writes x y z intensity as a KITTI .bin to `temp_path`; errors name `target`.
    /// \throws InputError when the cloud has no intensity, has ring or t, or the write fails.
    void writeKittiBin(const std::string &temp_path, const std::string &target, const PointCloud &cloud);

    /// \brief Reads a PCD v0.7 (ascii, binary, binary_compressed) with trav's own parser: x y z required,
    /// intensity / ring / t when present (a field's first value when its COUNT is more), any numeric type;
    /// NaN / inf positions skipped. The header is checked whole, against the limits and the file's size,
    /// before anything is allocated for the points.
    /// \throws InputError naming the file when missing, malformed, truncated or lacking x y z.
    PointCloud readPcd(const std::string &path);
    /// \brief The point count of a PCD from its header. \throws like readPcd().
    std::size_t pcdPointCount(const std::string &path);
    /// \brief Writes a binary PCD (x y z, and intensity, ring, t when present) to `temp_path`; errors name
    /// `target`.
    void writePcdBinary(const std::string &temp_path, const std::string &target, const PointCloud &cloud);
}  // namespace trav::drive::detail
