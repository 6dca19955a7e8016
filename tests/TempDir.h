#pragma once
// A temporary folder for one test, removed with everything in it when the test ends.
#include <stdlib.h>

#include <algorithm>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace trav::test
{
    class TempDir
    {
    public:
        TempDir()
        {
            std::string pattern = (std::filesystem::temp_directory_path() / "trav_test_XXXXXX").string();
            if (::mkdtemp(pattern.data()) == nullptr)
                throw std::runtime_error("mkdtemp failed for " + pattern);
            path_ = pattern;
        }
        TempDir(const TempDir &) = delete;
        TempDir &operator=(const TempDir &) = delete;
        ~TempDir()
        {
            std::error_code ignored;
            std::filesystem::remove_all(path_, ignored);
        }
        /// The path of `name` inside the folder.
        std::string file(const std::string &name) const
        {
            return (path_ / name).string();
        }
        std::string str() const
        {
            return path_.string();
        }
        const std::filesystem::path &path() const
        {
            return path_;
        }
        /// The names in the folder (not recursive), sorted.
        std::vector<std::string> entries() const
        {
            std::vector<std::string> names;
            for (const auto &entry : std::filesystem::directory_iterator(path_))
                names.push_back(entry.path().filename().string());
            std::sort(names.begin(), names.end());
            return names;
        }

    private:
        std::filesystem::path path_;
    };
}  // namespace trav::test
