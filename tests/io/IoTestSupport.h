#pragma once
/// \file
/// \brief Helpers of the trav::io tests: a temporary folder, small files, and checks of InputError
/// messages.

#include "TempDir.h"

#include "trav/core/Error.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <iterator>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace trav::io::test
{
    /// \brief A fresh folder under the system's temp folder, removed with its contents at the end.
    using TempDir = trav::test::TempDir;

    inline void writeText(const std::string &path, const std::string &text)
    {
        std::ofstream out(path, std::ios::binary);
        out << text;
    }

    inline std::string readText(const std::string &path)
    {
        std::ifstream in(path, std::ios::binary);
        return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }

    /// \brief Writes a binary 8-bit PGM; `rows` are top row first.
    inline void writePgm(const std::string &path, const std::vector<std::vector<int>> &rows)
    {
        std::ofstream out(path, std::ios::binary);
        out << "P5\n" << rows.front().size() << ' ' << rows.size() << "\n255\n";
        for (const auto &row : rows)
            for (const int value : row)
                out.put(static_cast<char>(static_cast<std::uint8_t>(value)));
    }

    /// \brief A map_server YAML: the standard keys with test defaults (image map.pgm, resolution 0.5,
    /// origin [1.0, -2.0, 0.0], negate 0, thresholds 0.65 / 0.196, no mode), changed by `changes`
    /// (std::nullopt removes a key; new keys are appended).
    inline std::string mapYaml(const std::map<std::string, std::optional<std::string>> &changes = {})
    {
        std::vector<std::pair<std::string, std::string>> fields = {
            {"image", "map.pgm"}, {"resolution", "0.5"},       {"origin", "[1.0, -2.0, 0.0]"},
            {"negate", "0"},      {"occupied_thresh", "0.65"}, {"free_thresh", "0.196"}};
        for (const auto &[key, value] : changes)
        {
            auto it = std::find_if(fields.begin(), fields.end(), [&](const auto &f) { return f.first == key; });
            if (it == fields.end() && value)
                fields.emplace_back(key, *value);
            else if (it != fields.end() && value)
                it->second = *value;
            else if (it != fields.end())
                fields.erase(it);
        }
        std::string yaml;
        for (const auto &[key, value] : fields)
            yaml += key + ": " + value + "\n";
        return yaml;
    }

    /// \brief Expects `call` to throw InputError whose message contains every one of `parts`.
    inline void expectInputError(const std::function<void()> &call, std::initializer_list<std::string> parts)
    {
        try
        {
            call();
            ADD_FAILURE() << "expected an InputError";
        }
        catch (const InputError &e)
        {
            const std::string message = e.what();
            for (const std::string &part : parts)
                EXPECT_NE(message.find(part), std::string::npos)
                    << "message '" << message << "' lacks '" << part << "'";
        }
    }
}  // namespace trav::io::test
