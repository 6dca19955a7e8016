// The only translation unit of trav::drive that sees PCL: writing the binary PCD sweeps of recorded drives (what
// trav reads, it reads with its own parser in PcdFiles.cpp).
#include "SweepFiles.h"

#include "trav/core/Error.h"

#include <pcl/PCLPointCloud2.h>
#include <pcl/io/pcd_io.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <limits>

namespace trav::drive::detail
{
    namespace
    {
        const pcl::PCLPointField *findField(const pcl::PCLPointCloud2 &cloud, const std::string &name)
        {
            const auto it = std::find_if(cloud.fields.begin(), cloud.fields.end(),
                                         [&](const pcl::PCLPointField &f) { return f.name == name; });
            return it == cloud.fields.end() ? nullptr : &*it;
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
