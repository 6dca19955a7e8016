#include "trav/eval/Calibration.h"

#include "trav/core/Error.h"
#include "trav/core/InputLimits.h"
#include "../common/JsonFields.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <vector>

namespace trav::eval
{
    float IsotonicCalibration::operator()(float traversability) const
    {
        if (std::isnan(traversability))
            return traversability;
        const float t = std::clamp(traversability, 0.0F, 1.0F);
        return probability[static_cast<std::size_t>(std::lround(254.0F * t))];
    }

    IsotonicCalibration fitIsotonicCalibration(const ScoreHistogram &labelled)
    {
        struct Block
        {
            double positives = 0.0;
            double cells = 0.0;
            int last_code = 0;  ///< the block covers codes up to this one
            double value() const
            {
                return positives / cells;
            }
        };
        IsotonicCalibration result;
        std::vector<Block> blocks;
        for (int code = 0; code <= 254; ++code)
        {
            const auto c = static_cast<std::uint8_t>(code);
            const std::uint64_t positives = labelled.positives(c), cells = positives + labelled.negatives(c);
            result.positives += positives;
            result.negatives += labelled.negatives(c);
            if (cells == 0)
                continue;
            blocks.push_back({static_cast<double>(positives), static_cast<double>(cells), code});
            // Pool adjacent violators: merge while the previous block's mean exceeds the new one's.
            while (blocks.size() > 1 && blocks[blocks.size() - 2].value() > blocks.back().value())
            {
                Block merged = blocks.back();
                blocks.pop_back();
                blocks.back().positives += merged.positives;
                blocks.back().cells += merged.cells;
                blocks.back().last_code = merged.last_code;
            }
        }
        if (result.positives == 0 || result.negatives == 0)
            throw InputError("calibration: needs both traversable and non-traversable labelled cells, got " +
                             std::to_string(result.positives) + " and " + std::to_string(result.negatives));
        // Each block's value over its codes: a code without cells takes the value of the next code with cells
        // above it (above the last one, the last block's).
        std::size_t block = 0;
        for (int code = 0; code <= 254; ++code)
        {
            while (block + 1 < blocks.size() && code > blocks[block].last_code)
                ++block;  // stops at the last block, which also owns the codes above it
            result.probability[static_cast<std::size_t>(code)] = static_cast<float>(blocks[block].value());
        }
        return result;
    }

    ScoreHistogram applyCalibration(const IsotonicCalibration &calibration, const ScoreHistogram &histogram)
    {
        ScoreHistogram out;
        for (int code = 0; code <= 254; ++code)
        {
            const auto c = static_cast<std::uint8_t>(code);
            const auto to = static_cast<std::uint8_t>(std::lround(254.0F * calibration.probability[static_cast<std::size_t>(code)]));
            out.add(to, true, histogram.positives(c));
            out.add(to, false, histogram.negatives(c));
        }
        return out;
    }

    std::string calibrationJson(const IsotonicCalibration &calibration, const std::string &fitted_on)
    {
        nlohmann::ordered_json json = {{"format", kCalibrationFormat},
                                       {"fitted_on", fitted_on},
                                       {"positives", calibration.positives},
                                       {"negatives", calibration.negatives},
                                       {"probability", calibration.probability}};
        return json.dump(2) + "\n";
    }

    IsotonicCalibration loadCalibration(const std::string &path)
    {
        requireRegularFile(path, path + " (calibration)");
        std::ifstream in(path);
        if (!in)
            throw InputError(path + ": cannot be read");
        nlohmann::json json;
        try
        {
            json = nlohmann::json::parse(in);
        }
        catch (const nlohmann::json::exception &e)
        {
            throw InputError(path + ": not JSON: " + e.what());
        }
        if (!json.is_object() || json.value("format", std::string()) != kCalibrationFormat)
            throw InputError(path + ": format: must be " + std::string(kCalibrationFormat));
        const auto values = json.find("probability");
        if (values == json.end() || !values->is_array() || values->size() != 255)
            throw InputError(path + ": probability: must be an array of 255 numbers");
        IsotonicCalibration calibration;
        for (std::size_t code = 0; code < 255; ++code)
        {
            const nlohmann::json &value = (*values)[code];
            if (!value.is_number() || !(value.get<double>() >= 0.0 && value.get<double>() <= 1.0))
                throw InputError(path + ": probability[" + std::to_string(code) + "]: must be a number in [0, 1]");
            calibration.probability[code] = value.get<float>();
            if (code > 0 && calibration.probability[code] < calibration.probability[code - 1])
                throw InputError(path + ": probability[" + std::to_string(code) + "]: decreases (a calibration is monotone)");
        }
        for (auto [name, count] : {std::pair{"positives", &calibration.positives}, std::pair{"negatives", &calibration.negatives}})
            if (json.contains(name))
                *count = static_cast<std::uint64_t>(json_fields::integer<std::int64_t>(json.at(name), path, name, 0));
        return calibration;
    }
}  // namespace trav::eval
