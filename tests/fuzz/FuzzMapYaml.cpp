// libFuzzer: a nav2 map_server / trav recorded map YAML (io::loadMap), beside a valid image.
#include "FuzzInput.h"
#include "trav/io/RecordedMapIO.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
    trav::fuzz::writeText("map/map.pgm", trav::fuzz::tinyPgm());
    const std::string yaml = trav::fuzz::writeFile("map/map.yaml", data, size);
    return trav::fuzz::expectOnlyInputErrors([&] { trav::io::loadMap(yaml); });
}
