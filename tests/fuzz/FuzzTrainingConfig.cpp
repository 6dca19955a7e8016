// libFuzzer: a training configuration (configs/*.yaml, learning::loadTrainingConfig).
#include "FuzzInput.h"
#include "trav/learning/TrainingConfig.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
    const std::string path = trav::fuzz::writeFile("training/config.yaml", data, size);
    return trav::fuzz::expectOnlyInputErrors([&] { trav::learning::loadTrainingConfig(path); });
}
