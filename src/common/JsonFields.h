#pragma once
/// \file
/// \brief Numbers out of a parsed JSON file, checked (private, header only: online and eval include it).
/// nlohmann's `get<int>()` converts whatever number it finds: a fraction is truncated, and a float beyond the
/// target's range is undefined behaviour (a libFuzzer finding: `"min_support": 5.3e19` into a long). Here a
/// field must be a number of the right kind within its range, or an InputError names the file and field.

#include "trav/core/Error.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <type_traits>

namespace trav::json_fields
{
    /// \brief `value` as an integer in [min, max] (an integral float such as 4.0 counts); a signed type.
    /// \throws InputError "<where>: <field>: ..." otherwise.
    template <typename Integer>
    Integer integer(const nlohmann::json &value, const std::string &where, const std::string &field,
                    Integer min = std::numeric_limits<Integer>::min(), Integer max = std::numeric_limits<Integer>::max())
    {
        static_assert(std::is_signed_v<Integer> && sizeof(Integer) <= sizeof(std::int64_t), "a signed integer type");
        const auto fail = [&] {
            throw InputError(where + ": " + field + ": must be an integer in [" + std::to_string(min) + ", " +
                             std::to_string(max) + "], got " + value.dump().substr(0, 40));
        };
        if (value.is_number_unsigned())
        {
            const auto v = value.get<std::uint64_t>();
            if (v > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()) ||
                static_cast<std::int64_t>(v) < static_cast<std::int64_t>(min) ||
                static_cast<std::int64_t>(v) > static_cast<std::int64_t>(max))
                fail();
            return static_cast<Integer>(v);
        }
        if (value.is_number_integer())
        {
            const auto v = value.get<std::int64_t>();
            if (v < static_cast<std::int64_t>(min) || v > static_cast<std::int64_t>(max))
                fail();
            return static_cast<Integer>(v);
        }
        if (value.is_number_float())
        {
            const double v = value.get<double>();
            // Compared as doubles before any conversion: the range check itself must not overflow.
            if (!(v >= static_cast<double>(min) && v <= static_cast<double>(max)) || std::floor(v) != v)
                fail();
            return static_cast<Integer>(v);
        }
        fail();
        return min;  // not reached
    }

    /// \brief `value` as a finite double. \throws InputError naming the field otherwise.
    inline double real(const nlohmann::json &value, const std::string &where, const std::string &field)
    {
        if (!value.is_number() || !std::isfinite(value.get<double>()))
            throw InputError(where + ": " + field + ": must be a finite number, got " + value.dump().substr(0, 40));
        return value.get<double>();
    }

    /// \brief `value` as a float: finite and within float's range. \throws InputError naming the field otherwise.
    inline float single(const nlohmann::json &value, const std::string &where, const std::string &field)
    {
        const double v = real(value, where, field);
        if (std::abs(v) > static_cast<double>(std::numeric_limits<float>::max()))
            throw InputError(where + ": " + field + ": " + value.dump().substr(0, 40) + " is beyond a float's range");
        return static_cast<float>(v);
    }
}  // namespace trav::json_fields
