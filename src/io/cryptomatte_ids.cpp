#include "io/cryptomatte.h"
#include "io/exr_import.h"

namespace capriccio::io {

bool apply_cryptomatte(ExrReader& exr, EPix& epix, LoadReport& report) {
    const auto layers = find_cryptomatte_layers(exr);
    const CryptomatteLayer* material = nullptr;
    const CryptomatteLayer* object = nullptr;
    const CryptomatteLayer* other = nullptr;
    for (const CryptomatteLayer& l : layers) {
        if (l.kind == CryptomatteLayer::Kind::Material && !material)
            material = &l;
        else if (l.kind == CryptomatteLayer::Kind::Object && !object)
            object = &l;
        else if (!other)
            other = &l;
    }
    auto note = [&](const CryptomatteLayer& l) {
        for (const auto& [id, coverage] : l.ranks) {
            report.channels.push_back(id.name);
            report.channels.push_back(coverage.name);
        }
    };
    if (object || other) {
        const CryptomatteLayer& l = object ? *object : *other;
        DecodedCryptomatte d = decode_cryptomatte(exr, l);
        note(l);
        epix.object = std::move(d.dominant);
        epix.objects = std::move(d.table);
        epix.object_coverage = std::move(d.coverage);
    }
    const CryptomatteLayer* for_materials = material ? material : (other ? other : object);
    if (!for_materials)
        return false;
    DecodedCryptomatte d = decode_cryptomatte(exr, *for_materials);
    if (!material) {
        report.warnings.push_back("no material Cryptomatte; materials come from '" +
                                  for_materials->name + "'");
    } else {
        note(*material);
    }
    epix.material = std::move(d.dominant);
    epix.materials = std::move(d.table);
    epix.material_coverage = std::move(d.coverage);
    return true;
}

} // namespace capriccio::io
