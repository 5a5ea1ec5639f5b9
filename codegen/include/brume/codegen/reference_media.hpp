// brume/codegen/reference_media.hpp - the external functions as their reference media.
//
// The snippet library (shaders/brume.glsl) only declares its external functions (the medium a
// march samples, the LUT a lookup reads); the user's shader defines them. A SPIR-V module must
// be complete, so each kernel module that needs them carries definitions, traced from each
// external's `reference<F>` (brume::ext in brume/kernel.hpp, where every external is described
// once). They are simple, smooth and positive, chosen so a GPU runtime can evaluate the same
// templates natively (F = float) and compare. They are test media, not physics.
#pragma once

#include <brume/kernel.hpp>
#include <brume/math.hpp>

namespace brume::reference_media {

/// The reference media as the external functions of the kernel descriptions
/// (brume/kernel.hpp): `externals::get<F>(ext::density{})` is a callable evaluating
/// ext::density::reference<F>.
struct externals {
    template <class F, class Tag>
    static auto get(Tag) {
        return [](const auto&... args) { return Tag::template reference<F>(args...); };
    }
};

}  // namespace brume::reference_media
