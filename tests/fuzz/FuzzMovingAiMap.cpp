// libFuzzer: a MovingAI .map file.
#include "FuzzInput.h"
#include "trav/io/MovingAiIO.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
    const std::string path = trav::fuzz::writeFile("movingai/fuzz.map", data, size);
    return trav::fuzz::expectOnlyInputErrors([&] { trav::io::loadMovingAiMap(path); });
}
