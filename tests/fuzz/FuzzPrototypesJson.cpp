// libFuzzer: a prototype bank (trav-prototypes/1, online::PrototypeBank::load); a bank that loads is also asked
// for similarities and fed a CRP update, so a file that loads but leaves the bank inconsistent is a finding too.
#include "FuzzInput.h"
#include "trav/online/PrototypeBank.h"

#include <ATen/ATen.h>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
    const std::string path = trav::fuzz::writeFile("bank/prototypes.json", data, size);
    return trav::fuzz::expectOnlyInputErrors([&] {
        trav::online::PrototypeBank bank = trav::online::PrototypeBank::load(path);
        const at::Tensor features = at::ones({3, bank.dimension()});
        bank.observe(features);
        bank.similarity(features);
    });
}
