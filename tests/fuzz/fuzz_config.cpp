// libFuzzer target: configuration YAML through ag::loadParamsYaml and ag::validate, then every
// resulting value is printed back with paramValues and re-set with setParam (a round trip).
#include "ag/params.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    static const std::string path = ag::fuzz::scratchDir() + "/config.yaml";
    ag::fuzz::writeBytes(path, data, size);
    ag::fuzz::expectOnlyAgErrors([&] {
        ag::Params p;
        ag::loadParamsYaml(p, path);
        ag::validate(p);
        ag::Params q;
        for (const auto &[key, value] : ag::paramValues(p)) {
            ag::setParam(q, key, value);
        }
        ag::validate(q);
    });
    return 0;
}
