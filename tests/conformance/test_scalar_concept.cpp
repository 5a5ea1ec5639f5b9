// conformance's per-operation bound type satisfies brume::scalar (brume/math.hpp), like float,
// double, the symbolic Float and the test stand-in.
#include <doctest/doctest.h>

#include <brume/conformance/bounded.hpp>

static_assert(brume::scalar<brume::conformance::bounded>);
static_assert(brume::vec3_of_scalar<brume::vec3<brume::conformance::bounded>>);

TEST_CASE("bounded's vec4 arithmetic follows the component values") {
    using B = brume::conformance::bounded;
    using V4 = brume::vec4<B>;
    const V4 a(B(1.0), B(2.0), B(3.0), B(4.0)), b(B(0.5), B(0.25), B(2.0), B(-1.0));
    const V4 c = a * b + a;
    CHECK(c.x.v == 1.5);
    CHECK(c.y.v == 2.5);
    CHECK(c.z.v == 9.0);
    CHECK(c.w.v == 0.0);
    CHECK(brume::generic::dot(a, b).v == 0.5 + 0.5 + 6.0 - 4.0);
}
