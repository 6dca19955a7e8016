// model.yaml's reader: no LibTorch symbol is needed to read what network a model folder holds (the fuzz build
// compiles this unit alone, tests/fuzz/CMakeLists.txt).
#include "trav/learning/ModelFiles.h"

#include "ModelFileParts.h"
#include "../common/YamlFile.h"

#include "trav/core/Error.h"

#include <yaml-cpp/yaml.h>

#include <filesystem>

namespace trav::learning
{
    namespace fs = std::filesystem;

    YAML::Node readModelFile(const std::string &dir, const char *format, std::string &file)
    {
        file = (fs::path(dir) / kModelConfigFile).string();
        if (!fs::is_regular_file(file))
            throw InputError(file + ": missing (not a trav model folder)");
        const YAML::Node root = yaml_file::load(file, file);
        if (!root.IsMap())
            throw InputError(file + ": not a YAML map");
        const auto found = modelField<std::string>(root, "format", file);
        if (found != format)
            throw InputError(file + ": format '" + found + "' is not " + format);
        return root;
    }

    NetworkConfig readNetworkFields(const YAML::Node &root, const std::string &file)
    {
        NetworkConfig config;
        config.backbone = parseBackbone(modelField<std::string>(root, "backbone", file), file + ": backbone");
        config.channels = parseInputChannels(modelField<std::string>(root, "input_channels", file), file + ": input_channels");
        config.feature_dim = modelField<int>(root, "feature_dim", file);
        config.base_width = modelField<int>(root, "base_width", file);
        config.bev_rows = modelField<int>(root, "bev_rows", file);
        config.bev_cols = modelField<int>(root, "bev_cols", file);
        config.resolution = modelField<double>(root, "resolution", file);
        throwIfInvalid(config, file);
        return config;
    }

    NetworkConfig readModelConfig(const std::string &dir)
    {
        std::string file;
        return readNetworkFields(readModelFile(dir, kModelFormat, file), file);
    }

}  // namespace trav::learning
