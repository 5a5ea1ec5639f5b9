// The symbolic scalar type satisfies brume::scalar, and its vec2 and vec4 trace the same
// arithmetic as vec3 (brume/detail/generic_vec.hpp): each component-wise operation records one
// scalar node per component.
#include <doctest/doctest.h>

#include <brume/codegen/symbolic.hpp>
#include <brume/math.hpp>

static_assert(brume::scalar<brume::codegen::Float>);
static_assert(brume::vec3_of_scalar<brume::codegen::Vec3>);
static_assert(!brume::vec3_of_scalar<brume::codegen::Vec2>);
static_assert(!brume::vec3_of_scalar<brume::codegen::Vec4>);

namespace {
// Each of these must compile for every vector size, with scalars on either side.
template <class V, class S>
V exercise(const V& a, const V& b, const S& s) {
    V c = (a + b) * s - s / a;
    c += b;
    c *= s;
    return brume::generic::mix(brume::generic::min(c, -a), brume::generic::max(a, b), s) +
           brume::generic::normalize(a) * brume::generic::dot(a, b);
}
}  // namespace

TEST_CASE("vec2, vec3 and vec4 of the symbolic Float have the same operations") {
    using brume::codegen::Float;
    using brume::codegen::Vec2;
    using brume::codegen::Vec3;
    using brume::codegen::Vec4;
    // Instantiated with the stand-in's plain double vectors is impossible (they are GLM), so
    // check that the symbolic instantiations exist and agree in shape.
    using R2 =
        decltype(exercise(std::declval<Vec2>(), std::declval<Vec2>(), std::declval<Float>()));
    using R3 =
        decltype(exercise(std::declval<Vec3>(), std::declval<Vec3>(), std::declval<Float>()));
    using R4 =
        decltype(exercise(std::declval<Vec4>(), std::declval<Vec4>(), std::declval<Float>()));
    CHECK(std::is_same_v<R2, Vec2>);
    CHECK(std::is_same_v<R3, Vec3>);
    CHECK(std::is_same_v<R4, Vec4>);
}
