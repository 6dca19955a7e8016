#include "trav/bev/SweepFuser.h"

#include "TileStore.h"

#include "trav/core/Error.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <string>
#include <utility>

namespace trav::bev
{
    namespace
    {
        constexpr std::uint16_t kMaxCount = 65535;
        constexpr float kFixedPoint = 256.0f;  ///< Voxel colours are 8.8 fixed point

        /// A rigid transform in float, applied as R p + t.
        struct FloatTransform
        {
            Eigen::Matrix3f R;
            Eigen::Vector3f t;

            explicit FloatTransform(const Eigen::Isometry3d &T)
                : R(T.linear().cast<float>()), t(T.translation().cast<float>())
            {
            }
            Eigen::Vector3f operator()(const Eigen::Vector3f &p) const
            {
                return R * p + t;
            }
        };

        std::uint16_t incremented(std::uint16_t count)
        {
            return count == kMaxCount ? count : static_cast<std::uint16_t>(count + 1);
        }

        void mergePosition(detail::Voxel &voxel, const Eigen::Vector3f &p)
        {
            voxel.points = incremented(voxel.points);
            const float weight = 1.0f / static_cast<float>(voxel.points);
            voxel.x += (p.x() - voxel.x) * weight;
            voxel.y += (p.y() - voxel.y) * weight;
            voxel.z += (p.z() - voxel.z) * weight;
        }

        std::uint16_t mergedChannel(std::uint16_t mean, std::uint8_t value, float weight)
        {
            const float updated = mean + (value * kFixedPoint - mean) * weight;
            return static_cast<std::uint16_t>(updated + 0.5f);
        }

        void mergeColour(detail::Voxel &voxel, const PointColour &colour)
        {
            if (!colour.coloured())
                return;
            voxel.coloured_points = incremented(voxel.coloured_points);
            const float weight = 1.0f / static_cast<float>(voxel.coloured_points);
            voxel.b = mergedChannel(voxel.b, colour.b, weight);
            voxel.g = mergedChannel(voxel.g, colour.g, weight);
            voxel.r = mergedChannel(voxel.r, colour.r, weight);
            voxel.camera = voxel.camera == kNoCamera || voxel.camera == colour.camera ? colour.camera : kFusedColour;
        }

        std::uint8_t roundedChannel(std::uint16_t fixed)
        {
            return static_cast<std::uint8_t>(std::min(255, (fixed + 128) >> 8));
        }

        PointColour colourOf(const detail::Voxel &voxel)
        {
            if (voxel.coloured_points == 0)
                return {};
            return {roundedChannel(voxel.b), roundedChannel(voxel.g), roundedChannel(voxel.r), voxel.camera};
        }

        /// Whether a tile may hold points within `margin` of the grid's extent, seen from `to_vehicle`.
        bool tileMayOverlap(const detail::Tile &tile, double tile_size, const FloatTransform &to_vehicle,
                            const BevGeometry &grid)
        {
            const float half_tile = static_cast<float>(0.5 * tile_size);
            const Eigen::Vector3f centre(static_cast<float>(tile.tx * tile_size) + half_tile,
                                         static_cast<float>(tile.ty * tile_size) + half_tile, 0.0f);
            const Eigen::Vector3f c = to_vehicle(centre);
            // Half the tile's diagonal, and room for points up to 10 m above or below a tilted vehicle.
            const float margin = 1.5f * half_tile + 10.0f * std::hypot(to_vehicle.R(0, 2), to_vehicle.R(1, 2));
            return std::fabs(c.x()) <= grid.halfExtentX() + margin && std::fabs(c.y()) <= grid.halfExtentY() + margin;
        }
    }  // namespace

    struct SweepFuser::Impl
    {
        explicit Impl(const BevOptions &o) : options(o), store(o.voxel_size, o.max_voxels, o.crop_radius)
        {
            live.radius2 = static_cast<float>(o.crop_radius * o.crop_radius);
        }

        BevOptions options;
        detail::TileStore store;
        detail::Liveness live;                                ///< as of the last add()
        std::uint32_t sweep = 0;                              ///< the newest sweep's number (1 = the first)
        std::deque<std::pair<std::uint32_t, double>> stamps;  ///< (sweep, stamp) of the sweeps kept
        std::vector<std::size_t> voxels_by_age;               ///< scratch of makeRoomFor(): live voxels by age
        // Scratch of insert(): the points in the odom frame, binned by tile (a counting sort).
        std::vector<Eigen::Vector3f> odom_points;
        std::vector<std::uint32_t> key_of_point;
        std::vector<std::uint32_t> bin_of_point;
        std::vector<std::uint32_t> bin_starts;
        std::vector<std::uint32_t> bin_fill;
        std::vector<std::uint32_t> points_by_bin;
        detail::VoxelAddress bins_origin;  ///< the vehicle's tile
        std::int64_t bins_reach = 0;       ///< bins reach this many tiles from the vehicle's
        std::int64_t bins_side = 0;

        std::uint32_t oldestSweepToKeep(double stamp);
        void makeRoomFor(std::size_t new_points);
        void insert(const std::vector<Eigen::Vector3f> &xyz, const std::vector<PointColour> &colours,
                    const FloatTransform &to_odom);
        void binPoints(const std::vector<Eigen::Vector3f> &xyz, const FloatTransform &to_odom);
        void insertBin(std::size_t bin, const std::vector<PointColour> &colours);
        std::size_t liveCount() const;
    };

    std::uint32_t SweepFuser::Impl::oldestSweepToKeep(double stamp)
    {
        const auto max_age = static_cast<std::uint32_t>(options.max_age_sweeps);
        const std::uint32_t by_count = max_age > 0 && sweep >= max_age ? sweep - max_age + 1 : 1;
        if (options.max_age_s <= 0.0)
            return by_count;  // no stamps to keep
        stamps.emplace_back(sweep, stamp);
        std::uint32_t keep_from = by_count;
        if (std::isfinite(stamp))
            for (auto it = stamps.rbegin(); it != stamps.rend(); ++it)
                if (std::isfinite(it->second) && it->second < stamp - options.max_age_s)
                {
                    keep_from = std::max(keep_from, it->first + 1);
                    break;
                }
        while (!stamps.empty() && stamps.front().first < keep_from)
            stamps.pop_front();
        return keep_from;
    }

    void SweepFuser::Impl::makeRoomFor(std::size_t new_points)
    {
        const std::size_t limit = store.maxVoxels();
        if (store.stored() + new_points <= limit)
            return;
        // Keep the newest sweeps whose voxels leave room for this sweep's points and the next one's (so that
        // this does not happen on every sweep); age 0 = this sweep, which has no voxels yet.
        const std::size_t room = std::min(limit, 2 * new_points);
        voxels_by_age.assign(static_cast<std::size_t>(sweep - std::min(sweep, live.keep_from)) + 1, 0);
        store.countByAge(live, sweep, voxels_by_age);
        std::size_t kept = 0;
        std::uint32_t age = 0;
        for (; age < voxels_by_age.size() && kept + voxels_by_age[age] + room <= limit; ++age)
            kept += voxels_by_age[age];
        // The loop stops at an age that has voxels (age 0 has none, and room <= limit), so age < sweep.
        if (age < voxels_by_age.size())
            live.keep_from = std::max(live.keep_from, sweep - age + 1);
        store.compactAll(live);
    }

    /// Moves the points into the odom frame and sorts those in range by tile (a counting sort into
    /// points_by_bin, bin_starts over the tiles around the vehicle), so that insert() works tile by tile with
    /// the tile's voxels and index in the cache.
    void SweepFuser::Impl::binPoints(const std::vector<Eigen::Vector3f> &xyz, const FloatTransform &to_odom)
    {
        constexpr std::uint32_t kOutOfRange = ~std::uint32_t{0};
        bins_reach = static_cast<std::int64_t>(std::ceil(options.crop_radius / store.tileSize())) + 1;
        bins_side = 2 * bins_reach + 1;
        points_by_bin.clear();
        bin_starts.assign(1, 0);
        if (!store.addressOf(Eigen::Vector3f(live.centre.x(), live.centre.y(), 0.0f), bins_origin))
            return;  // the vehicle is beyond the coordinates voxels can have: nothing goes in
        odom_points.resize(xyz.size());
        key_of_point.resize(xyz.size());
        bin_of_point.resize(xyz.size());
        bin_starts.assign(static_cast<std::size_t>(bins_side * bins_side) + 1, 0);
        for (std::size_t i = 0; i < xyz.size(); ++i)
        {
            const Eigen::Vector3f p = to_odom(xyz[i]);
            odom_points[i] = p;
            const float dx = p.x() - live.centre.x();
            const float dy = p.y() - live.centre.y();
            detail::VoxelAddress address;
            const bool in_range = dx * dx + dy * dy <= live.radius2 && store.addressOf(p, address);
            key_of_point[i] = address.local_key;
            const std::int64_t bin =
                (address.tx - bins_origin.tx + bins_reach) + (address.ty - bins_origin.ty + bins_reach) * bins_side;
            bin_of_point[i] = in_range ? static_cast<std::uint32_t>(bin) : kOutOfRange;
            if (in_range)
                ++bin_starts[bin_of_point[i] + 1];
        }
        for (std::size_t b = 1; b < bin_starts.size(); ++b)
            bin_starts[b] += bin_starts[b - 1];
        points_by_bin.resize(bin_starts.back());
        bin_fill.assign(bin_starts.begin(), bin_starts.end() - 1);
        for (std::size_t i = 0; i < xyz.size(); ++i)
            if (bin_of_point[i] != kOutOfRange)
                points_by_bin[bin_fill[bin_of_point[i]]++] = static_cast<std::uint32_t>(i);
    }

    void SweepFuser::Impl::insertBin(std::size_t bin, const std::vector<PointColour> &colours)
    {
        constexpr std::uint32_t kSlotAhead = 8;   // points ahead whose index slot is fetched
        constexpr std::uint32_t kVoxelAhead = 4;  // points ahead whose voxel is fetched
        const std::uint32_t begin = bin_starts[bin];
        const std::uint32_t end = bin_starts[bin + 1];
        const auto side = static_cast<std::size_t>(bins_side);
        detail::Tile &tile = store.tileAt(bins_origin.tx - bins_reach + static_cast<std::int64_t>(bin % side),
                                          bins_origin.ty - bins_reach + static_cast<std::int64_t>(bin / side));
        detail::Voxel *voxel = nullptr;
        std::uint32_t voxel_key = 0;
        for (std::uint32_t k = begin; k < end; ++k)
        {
            if (k + kSlotAhead < end)
                store.prefetchSlot(tile, key_of_point[points_by_bin[k + kSlotAhead]]);
            if (k + kVoxelAhead < end)
                store.prefetchVoxel(tile, key_of_point[points_by_bin[k + kVoxelAhead]]);
            const std::uint32_t i = points_by_bin[k];
            if (voxel == nullptr || key_of_point[i] != voxel_key)
            {
                voxel_key = key_of_point[i];
                voxel = store.voxelIn(tile, voxel_key, live, sweep);
                if (voxel == nullptr)
                    continue;
            }
            mergePosition(*voxel, odom_points[i]);
            if (!colours.empty())
                mergeColour(*voxel, colours[i]);
        }
    }

    void SweepFuser::Impl::insert(const std::vector<Eigen::Vector3f> &xyz, const std::vector<PointColour> &colours,
                                  const FloatTransform &to_odom)
    {
        binPoints(xyz, to_odom);
        for (std::size_t bin = 0; bin + 1 < bin_starts.size(); ++bin)
            if (bin_starts[bin] != bin_starts[bin + 1])
                insertBin(bin, colours);
    }

    std::size_t SweepFuser::Impl::liveCount() const
    {
        std::size_t count = 0;
        for (const detail::Tile &tile : store.tiles())
            for (const detail::Voxel &voxel : tile.voxels)
                count += live.isLive(voxel) ? 1 : 0;
        return count;
    }

    SweepFuser::SweepFuser(const BevOptions &options)
    {
        throwIfInvalid(options, "BEV options");
        impl_ = std::make_unique<Impl>(options);
    }

    SweepFuser::~SweepFuser() = default;
    SweepFuser::SweepFuser(SweepFuser &&) noexcept = default;
    SweepFuser &SweepFuser::operator=(SweepFuser &&) noexcept = default;

    void SweepFuser::add(const ColouredCloud &points_vehicle, const Eigen::Isometry3d &T_odom_vehicle, double stamp)
    {
        add(points_vehicle.xyz, points_vehicle.colour, T_odom_vehicle, Eigen::Isometry3d::Identity(), stamp);
    }

    void SweepFuser::add(const std::vector<Eigen::Vector3f> &xyz, const std::vector<PointColour> &colours,
                         const Eigen::Isometry3d &T_odom_vehicle, const Eigen::Isometry3d &T_vehicle_points,
                         double stamp)
    {
        if (!colours.empty() && colours.size() != xyz.size())
            throw InputError("SweepFuser::add: " + std::to_string(colours.size()) + " colours for " +
                             std::to_string(xyz.size()) + " points");
        Impl &d = *impl_;
        ++d.sweep;
        // Never lower: expired voxels may still be stored.
        d.live.keep_from = std::max(d.live.keep_from, d.oldestSweepToKeep(stamp));
        d.live.centre = T_odom_vehicle.translation().head<2>().cast<float>();
        d.store.maintain(d.live, d.sweep);
        d.makeRoomFor(xyz.size());
        d.insert(xyz, colours, FloatTransform(T_odom_vehicle * T_vehicle_points));
    }

    ColouredCloud SweepFuser::inVehicleFrame(const Eigen::Isometry3d &T_odom_vehicle, const BevGeometry *within) const
    {
        ColouredCloud out;
        inVehicleFrame(T_odom_vehicle, out, within);
        return out;
    }

    void SweepFuser::inVehicleFrame(const Eigen::Isometry3d &T_odom_vehicle, ColouredCloud &out,
                                    const BevGeometry *within) const
    {
        const FloatTransform to_vehicle(T_odom_vehicle.inverse());
        const auto half_x = static_cast<float>(within ? within->halfExtentX() : 0.0);
        const auto half_y = static_cast<float>(within ? within->halfExtentY() : 0.0);
        out.xyz.resize(impl_->store.stored());
        out.colour.resize(impl_->store.stored());
        std::size_t count = 0;
        for (const detail::Tile &tile : impl_->store.tiles())
        {
            if (within && !tileMayOverlap(tile, impl_->store.tileSize(), to_vehicle, *within))
                continue;
            // Every voxel is written; `count` moves on for the kept ones (no unpredictable branches).
            for (const detail::Voxel &voxel : tile.voxels)
            {
                const Eigen::Vector3f p = to_vehicle(Eigen::Vector3f(voxel.x, voxel.y, voxel.z));
                const bool inside = !within || ((std::fabs(p.x()) <= half_x) & (std::fabs(p.y()) <= half_y));
                out.xyz[count] = p;
                out.colour[count] = colourOf(voxel);
                count += (impl_->live.isLive(voxel) & inside) ? 1 : 0;
            }
        }
        out.xyz.resize(count);
        out.colour.resize(count);
    }

    ColouredCloud SweepFuser::inOdomFrame() const
    {
        return inVehicleFrame(Eigen::Isometry3d::Identity());
    }

    std::size_t SweepFuser::size() const
    {
        return impl_->liveCount();
    }

    std::size_t SweepFuser::storedVoxels() const
    {
        return impl_->store.stored();
    }

    std::uint32_t SweepFuser::sweepCount() const
    {
        return impl_->sweep;
    }

    std::size_t SweepFuser::memoryBytes() const
    {
        return impl_->store.memoryBytes();
    }

    std::size_t SweepFuser::memoryBound() const
    {
        return impl_->store.memoryBound();
    }

    void SweepFuser::clear()
    {
        impl_->store.clear();
        impl_->stamps.clear();
        impl_->sweep = 0;
        impl_->live.keep_from = 1;
    }
}  // namespace trav::bev
