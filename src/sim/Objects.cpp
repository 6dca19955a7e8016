#include "Objects.h"

#include <cmath>
#include <limits>

namespace trav::sim::detail
{
    namespace
    {
        Eigen::Vector3d toLocal(const Primitive &primitive, const Eigen::Vector3d &v)
        {
            return {primitive.cos_yaw * v.x() + primitive.sin_yaw * v.y(),
                    -primitive.sin_yaw * v.x() + primitive.cos_yaw * v.y(), v.z()};
        }

        Eigen::Vector3d toWorld(const Primitive &primitive, const Eigen::Vector3d &v)
        {
            return {primitive.cos_yaw * v.x() - primitive.sin_yaw * v.y(),
                    primitive.sin_yaw * v.x() + primitive.cos_yaw * v.y(), v.z()};
        }

        /// Smallest root of a t^2 + 2 b t + c = 0 in (t_min, t_max).
        std::optional<double> firstRoot(double a, double b, double c, double t_min, double t_max)
        {
            const double discriminant = b * b - a * c;
            if (discriminant < 0.0 || a <= 0.0)
                return std::nullopt;
            const double root = std::sqrt(discriminant);
            const double t0 = (-b - root) / a;
            const double t1 = (-b + root) / a;
            if (t0 > t_min && t0 < t_max)
                return t0;
            if (t1 > t_min && t1 < t_max)
                return t1;
            return std::nullopt;
        }

        std::optional<ObjectIntersection> intersectEllipsoid(const Primitive &primitive, const Eigen::Vector3d &o,
                                                             const Eigen::Vector3d &d, double t_min, double t_max)
        {
            const Eigen::Vector3d &half = primitive.object.half_extents;
            const Eigen::Vector3d os = o.cwiseQuotient(half);
            const Eigen::Vector3d ds = d.cwiseQuotient(half);
            const auto t = firstRoot(ds.squaredNorm(), os.dot(ds), os.squaredNorm() - 1.0, t_min, t_max);
            if (!t)
                return std::nullopt;
            const Eigen::Vector3d p = o + *t * d;
            const Eigen::Vector3d gradient = p.cwiseQuotient(half.cwiseProduct(half));
            return ObjectIntersection{*t, gradient.normalized()};
        }

        std::optional<ObjectIntersection> intersectBox(const Primitive &primitive, const Eigen::Vector3d &o,
                                                       const Eigen::Vector3d &d, double t_min, double t_max)
        {
            const Eigen::Vector3d &half = primitive.object.half_extents;
            double enter = -std::numeric_limits<double>::infinity();
            double leave = std::numeric_limits<double>::infinity();
            int enter_axis = 0;
            int leave_axis = 0;
            for (int axis = 0; axis < 3; ++axis)
            {
                if (std::abs(d[axis]) < 1e-12)
                {
                    if (std::abs(o[axis]) > half[axis])
                        return std::nullopt;
                    continue;
                }
                double t0 = (-half[axis] - o[axis]) / d[axis];
                double t1 = (half[axis] - o[axis]) / d[axis];
                if (t0 > t1)
                    std::swap(t0, t1);
                if (t0 > enter)
                {
                    enter = t0;
                    enter_axis = axis;
                }
                if (t1 < leave)
                {
                    leave = t1;
                    leave_axis = axis;
                }
            }
            if (enter > leave)
                return std::nullopt;
            const bool from_outside = enter > t_min;
            const double t = from_outside ? enter : leave;
            if (!(t > t_min && t < t_max))
                return std::nullopt;
            const int axis = from_outside ? enter_axis : leave_axis;
            Eigen::Vector3d normal = Eigen::Vector3d::Zero();
            normal[axis] = (o[axis] + t * d[axis]) > 0.0 ? 1.0 : -1.0;
            return ObjectIntersection{t, normal};
        }

        std::optional<ObjectIntersection> intersectCylinder(const Primitive &primitive, const Eigen::Vector3d &o,
                                                            const Eigen::Vector3d &d, double t_min, double t_max)
        {
            const double radius = primitive.object.half_extents.x();
            const double half_height = primitive.object.half_extents.z();
            std::optional<ObjectIntersection> best;
            const auto consider = [&](double t, const Eigen::Vector3d &normal) {
                if (t > t_min && t < t_max && (!best || t < best->t))
                    best = ObjectIntersection{t, normal};
            };
            const double a = d.x() * d.x() + d.y() * d.y();
            const double b = o.x() * d.x() + o.y() * d.y();
            const double c = o.x() * o.x() + o.y() * o.y() - radius * radius;
            if (a > 1e-12 && b * b - a * c >= 0.0)
            {
                const double root = std::sqrt(b * b - a * c);
                for (const double t : {(-b - root) / a, (-b + root) / a})
                {
                    const Eigen::Vector3d p = o + t * d;
                    if (std::abs(p.z()) <= half_height)
                        consider(t, Eigen::Vector3d(p.x(), p.y(), 0.0).normalized());
                }
            }
            if (std::abs(d.z()) > 1e-12)
                for (const double cap : {half_height, -half_height})
                {
                    const double t = (cap - o.z()) / d.z();
                    const Eigen::Vector3d p = o + t * d;
                    if (p.x() * p.x() + p.y() * p.y() <= radius * radius)
                        consider(t, Eigen::Vector3d(0.0, 0.0, cap > 0.0 ? 1.0 : -1.0));
                }
            return best;
        }

        /// Footprint half sizes: the cross-section at the lowest obstructing height, thin parts widened.
        Eigen::Vector2d footprintOf(const WorldObject &object, double ground_z, bool &obstructs)
        {
            const Eigen::Vector3d &half = object.half_extents;
            const double bottom = object.centre.z() - half.z();
            const double top = object.centre.z() + half.z();
            obstructs = bottom < ground_z + kObstructionClearance && top > ground_z;
            if (object.shape != ObjectShape::Ellipsoid)
                return half.head<2>().cwiseMax(kMinFootprintHalfWidth);
            const double z = std::clamp(object.centre.z(), ground_z, ground_z + kObstructionClearance);
            const double u = (z - object.centre.z()) / half.z();
            const double scale = std::sqrt(std::max(0.0, 1.0 - u * u));
            return (half.head<2>() * scale).cwiseMax(kMinFootprintHalfWidth);
        }

        Eigen::Vector4d aabbOf(const Primitive &primitive)
        {
            const Eigen::Vector2d half = primitive.object.half_extents.head<2>().cwiseMax(primitive.footprint_half);
            const double ex = std::abs(primitive.cos_yaw) * half.x() + std::abs(primitive.sin_yaw) * half.y();
            const double ey = std::abs(primitive.sin_yaw) * half.x() + std::abs(primitive.cos_yaw) * half.y();
            const Eigen::Vector3d &c = primitive.object.centre;
            return {c.x() - ex, c.y() - ey, c.x() + ex, c.y() + ey};
        }

        bool insideShape(const Primitive &primitive, double x, double y, const Eigen::Vector2d &half)
        {
            const Eigen::Vector3d local = toLocal(
                primitive, Eigen::Vector3d(x - primitive.object.centre.x(), y - primitive.object.centre.y(), 0.0));
            if (primitive.object.shape == ObjectShape::Box)
                return std::abs(local.x()) <= half.x() && std::abs(local.y()) <= half.y();
            const double u = local.x() / half.x();
            const double v = local.y() / half.y();
            return u * u + v * v <= 1.0;
        }
    }  // namespace

    Primitive makePrimitive(const WorldObject &object, double ground_z)
    {
        Primitive primitive;
        primitive.object = object;
        primitive.cos_yaw = std::cos(object.yaw);
        primitive.sin_yaw = std::sin(object.yaw);
        primitive.ground_z = ground_z;
        bool obstructs = false;
        primitive.footprint_half = footprintOf(object, ground_z, obstructs);
        primitive.obstructs = obstructs && !isTraversableClass(object.surface);
        primitive.top_z = object.centre.z() + object.half_extents.z();
        primitive.aabb = aabbOf(primitive);
        return primitive;
    }

    std::optional<ObjectIntersection> intersect(const Primitive &primitive, const Eigen::Vector3d &origin,
                                                const Eigen::Vector3d &direction, double t_min, double t_max)
    {
        const Eigen::Vector3d o = toLocal(primitive, origin - primitive.object.centre);
        const Eigen::Vector3d d = toLocal(primitive, direction);
        std::optional<ObjectIntersection> hit;
        switch (primitive.object.shape)
        {
        case ObjectShape::Ellipsoid:
            hit = intersectEllipsoid(primitive, o, d, t_min, t_max);
            break;
        case ObjectShape::Box:
            hit = intersectBox(primitive, o, d, t_min, t_max);
            break;
        case ObjectShape::Cylinder:
            hit = intersectCylinder(primitive, o, d, t_min, t_max);
            break;
        }
        if (hit)
            hit->normal = toWorld(primitive, hit->normal);
        return hit;
    }

    bool inFootprint(const Primitive &primitive, double x, double y)
    {
        return primitive.obstructs && insideShape(primitive, x, y, primitive.footprint_half);
    }

    ObjectGrid makeObjectGrid(const std::vector<Primitive> &primitives, const WorldBounds &bounds, double cell)
    {
        ObjectGrid grid;
        grid.x0 = bounds.min_x;
        grid.y0 = bounds.min_y;
        grid.cell = cell;
        grid.nx = std::max(1, static_cast<int>(std::ceil((bounds.max_x - bounds.min_x) / cell)));
        grid.ny = std::max(1, static_cast<int>(std::ceil((bounds.max_y - bounds.min_y) / cell)));
        const std::size_t cells = static_cast<std::size_t>(grid.nx) * static_cast<std::size_t>(grid.ny);
        std::vector<std::vector<std::uint32_t>> lists(cells);
        grid.max_top.assign(cells, -std::numeric_limits<float>::infinity());
        for (std::size_t k = 0; k < primitives.size(); ++k)
        {
            const Eigen::Vector4d &box = primitives[k].aabb;
            const int i0 = std::clamp(static_cast<int>(std::floor((box[0] - grid.x0) / cell)), 0, grid.nx - 1);
            const int j0 = std::clamp(static_cast<int>(std::floor((box[1] - grid.y0) / cell)), 0, grid.ny - 1);
            const int i1 = std::clamp(static_cast<int>(std::floor((box[2] - grid.x0) / cell)), 0, grid.nx - 1);
            const int j1 = std::clamp(static_cast<int>(std::floor((box[3] - grid.y0) / cell)), 0, grid.ny - 1);
            for (int j = j0; j <= j1; ++j)
                for (int i = i0; i <= i1; ++i)
                {
                    const std::size_t index =
                        static_cast<std::size_t>(j) * static_cast<std::size_t>(grid.nx) + static_cast<std::size_t>(i);
                    lists[index].push_back(static_cast<std::uint32_t>(k));
                    grid.max_top[index] = std::max(grid.max_top[index], static_cast<float>(primitives[k].top_z));
                }
        }
        grid.offsets.reserve(cells + 1);
        grid.offsets.push_back(0);
        for (const auto &list : lists)
        {
            grid.items.insert(grid.items.end(), list.begin(), list.end());
            grid.offsets.push_back(static_cast<std::uint32_t>(grid.items.size()));
        }
        return grid;
    }

    int objectCellOf(const ObjectGrid &grid, double x, double y)
    {
        const double gx = std::floor((x - grid.x0) / grid.cell);
        const double gy = std::floor((y - grid.y0) / grid.cell);
        if (gx < 0.0 || gy < 0.0 || gx >= grid.nx || gy >= grid.ny)
            return -1;
        return static_cast<int>(gy) * grid.nx + static_cast<int>(gx);
    }
}  // namespace trav::sim::detail
