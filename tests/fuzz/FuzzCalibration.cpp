// libFuzzer: a calibration.json (trav-calibration/1, eval::loadCalibration).
#include "FuzzInput.h"
#include "trav/eval/Calibration.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
    const std::string path = trav::fuzz::writeFile("calibration/calibration.json", data, size);
    return trav::fuzz::expectOnlyInputErrors([&] { trav::eval::loadCalibration(path); });
}
