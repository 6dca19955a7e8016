#include "SweepFiles.h"

#include "trav/core/Error.h"

#include <filesystem>

namespace trav::drive::detail
{
    std::optional<SweepKind> sweepKindOf(const std::string &path)
    {
        const std::string extension = std::filesystem::path(path).extension().string();
        if (extension == ".bin")
            return SweepKind::KittiBin;
        if (extension == ".pcd")
            return SweepKind::Pcd;
        return std::nullopt;
    }

    PointCloud readSweepFile(const std::string &path)
    {
        const std::optional<SweepKind> kind = sweepKindOf(path);
        if (!kind)
            throw InputError(path + ": unknown sweep file type (expected .bin or .pcd)");
        return *kind == SweepKind::KittiBin ? readKittiBin(path) : readPcd(path);
    }

    std::size_t sweepFilePointCount(const std::string &path)
    {
        const std::optional<SweepKind> kind = sweepKindOf(path);
        if (!kind)
            throw InputError(path + ": unknown sweep file type (expected .bin or .pcd)");
        return *kind == SweepKind::KittiBin ? kittiBinPointCount(path) : pcdPointCount(path);
    }
}  // namespace trav::drive::detail
