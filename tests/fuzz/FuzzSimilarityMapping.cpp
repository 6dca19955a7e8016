// libFuzzer: a similarity mapping (trav-similarity-mapping/1, online::loadSimilarityMapping); a mapping that loads
// must map every similarity in [-1, 1] into [0, 1] and keep its order.
#include "FuzzInput.h"
#include "trav/online/SimilarityMapping.h"

#include <cstdlib>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
    const std::string path = trav::fuzz::writeFile("mapping/similarity_mapping.json", data, size);
    return trav::fuzz::expectOnlyInputErrors([&] {
        const trav::online::SimilarityMapping mapping = trav::online::loadSimilarityMapping(path);
        float previous = 0.0f;
        for (int step = 0; step <= 20; ++step)
        {
            const float t = mapping(-1.0f + 0.1f * static_cast<float>(step));
            if (!(t >= 0.0f && t <= 1.0f) || t < previous)
                std::abort();  // a loaded mapping outside [0, 1] or not monotone: a finding
            previous = t;
        }
    });
}
