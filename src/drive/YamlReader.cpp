#include "YamlReader.h"

#include "../common/YamlFile.h"

#include <limits>

namespace trav::drive::detail
{
    YAML::Node loadYamlFile(const std::string &path)
    {
        return yaml_file::load(path, path);
    }

    std::optional<std::uint16_t> parseClassId(const YAML::Node &node)
    {
        const std::optional<long long> number = YamlFields::integerOf(node);
        if (!number || *number < 0 || *number > std::numeric_limits<std::uint16_t>::max())
            return std::nullopt;
        return static_cast<std::uint16_t>(*number);
    }

    std::vector<std::uint16_t> requireIdList(const YamlFields &fields, const std::string &key)
    {
        const YAML::Node value = fields.requireSequence(key);
        std::vector<std::uint16_t> ids;
        for (std::size_t i = 0; i < value.size(); ++i)
        {
            const std::optional<std::uint16_t> id = parseClassId(value[i]);
            if (!id)
                fields.fail(key, "element " + std::to_string(i) + " is not a class id (an integer in [0, 65535])");
            ids.push_back(*id);
        }
        return ids;
    }
}  // namespace trav::drive::detail
