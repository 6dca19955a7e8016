// libFuzzer: the image of a nav2 map_server map (any format OpenCV decodes), under a valid YAML.
#include "FuzzInput.h"
#include "trav/io/RecordedMapIO.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
    const std::string yaml = trav::fuzz::writeText(
        "image/map.yaml", "image: map.img\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\n"
                          "free_thresh: 0.196\n");
    trav::fuzz::writeFile("image/map.img", data, size);
    return trav::fuzz::expectOnlyInputErrors([&] { trav::io::loadMap(yaml); });
}
