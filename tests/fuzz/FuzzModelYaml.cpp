// libFuzzer: a saved model's model.yaml (trav-model/1, learning::readModelConfig: the network it describes).
#include "FuzzInput.h"
#include "trav/learning/ModelFiles.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
    trav::fuzz::writeFile("model/model.yaml", data, size);
    const std::string dir = (trav::fuzz::scratch() / "model").string();
    return trav::fuzz::expectOnlyInputErrors([&] { trav::learning::readModelConfig(dir); });
}
