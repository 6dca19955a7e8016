#pragma once
/// \file
/// \brief The command-line flag of each options field, so that an options struct's validate() message names what
/// the user typed: "trav run: prototypes.min_support: must be >= 1" becomes "trav run: --min-support
/// (prototypes.min_support): must be >= 1". The libraries keep naming their fields (they know no CLI).

#include "trav/core/Error.h"

#include <CLI/CLI.hpp>

#include <string>
#include <utility>
#include <vector>

namespace trav::app
{
    class FlagNames
    {
    public:
        /// \brief `flag` sets `field` (the path validate() names, e.g. "prototypes.min_support").
        void add(std::string flag, std::string field)
        {
            fields_.emplace_back(std::move(field), std::move(flag));
        }

        /// \brief `message` with the longest bound field that it names as a whole word given its flag.
        std::string explain(const std::string &message) const
        {
            const std::pair<std::string, std::string> *best = nullptr;
            std::size_t best_at = std::string::npos;
            for (const auto &binding : fields_)
            {
                const std::size_t at = wholeWord(message, binding.first);
                if (at != std::string::npos && (best == nullptr || binding.first.size() > best->first.size()))
                {
                    best = &binding;
                    best_at = at;
                }
            }
            if (best == nullptr)
                return message;
            return message.substr(0, best_at) + best->second + " (" + best->first + ")" +
                   message.substr(best_at + best->first.size());
        }

        /// \brief Runs `work`; an InputError naming a bound field comes out naming its flag too.
        template <typename Work>
        auto explainErrorsOf(Work &&work) const -> decltype(work())
        {
            try
            {
                return work();
            }
            catch (const InputError &e)
            {
                throw InputError(explain(e.what()));
            }
        }

    private:
        /// Where `field` stands in `text` not as part of a longer name or path, else npos.
        static std::size_t wholeWord(const std::string &text, const std::string &field)
        {
            const auto part = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.'; };
            for (std::size_t at = text.find(field); at != std::string::npos; at = text.find(field, at + 1))
            {
                const bool starts = at == 0 || !part(text[at - 1]);
                const std::size_t end = at + field.size();
                const bool ends = end == text.size() || !part(text[end]) || (text[end] == '.' && (end + 1 == text.size() || text[end + 1] == ' '));
                if (starts && ends)
                    return at;
            }
            return std::string::npos;
        }

        std::vector<std::pair<std::string, std::string>> fields_;  ///< (field, flag)
    };

    /// \brief command.add_option(flag, variable, description), remembering that `flag` sets `field`.
    template <typename T>
    CLI::Option *addFieldOption(CLI::App &command, FlagNames &flags, const std::string &flag, const std::string &field,
                                T &variable, const std::string &description)
    {
        flags.add(flag, field);
        return command.add_option(flag, variable, description);
    }
}  // namespace trav::app
