#pragma once
/// \file
/// \brief Internal helpers of trav::drive: CSV cells, decimal stamps and numbers as text.

#include <optional>
#include <string>
#include <vector>

namespace trav::drive::detail
{
    /// \brief The cells of one CSV line (no quoting), a trailing '\r' removed.
    std::vector<std::string> splitCsvLine(std::string line);

    /// \brief Whether `text` is a stamp: digits, optionally '.' and more digits ("12", "12.5").
    bool isDecimalStamp(const std::string &text);

    /// \brief Compares two decimal stamps exactly, digit by digit: < 0, 0, > 0 like strcmp.
    int compareDecimalStamps(const std::string &a, const std::string &b);

    /// \brief The whole of `text` as a finite double, or std::nullopt.
    std::optional<double> parseFiniteDouble(const std::string &text);

    /// \brief The shortest text that reads back as exactly the same double ("1" stays "1").
    std::string formatNumber(double value);

    /// \brief A double-quoted YAML string.
    std::string quotedYaml(const std::string &text);

    /// \brief Whether `name` is usable as a file stem or camera name: non-empty, only letters, digits,
    /// '.', '_', '-', and not "." or "..".
    bool isSafeName(const std::string &name);

    /// \brief Empty when `path` is a usable relative path inside a drive (non-empty, not absolute, no ".."
    /// component, no ',' or newline), else why not.
    std::string relativePathProblem(const std::string &path);
}  // namespace trav::drive::detail
