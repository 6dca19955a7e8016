#pragma once
/// \file
/// \brief The error types of trav. Every bad input is reported as an InputError whose message names the
/// file, field or value and says why; command-line programs turn it into exit code 2.

#include <stdexcept>
#include <string>

namespace trav
{
    /// \brief Bad input: a missing or malformed file, a wrong field, a value out of range, a state out of
    /// bounds. The message is meant for a person and names what was wrong.
    class InputError : public std::runtime_error
    {
    public:
        explicit InputError(const std::string &message) : std::runtime_error(message)
        {
        }
    };

    /// \brief Throws InputError(context + ": " + problem) when an options struct's validate() found a problem.
    template <typename Options>
    void throwIfInvalid(const Options &options, const std::string &context)
    {
        const std::string problem = options.validate();
        if (!problem.empty())
            throw InputError(context + ": " + problem);
    }
}  // namespace trav
