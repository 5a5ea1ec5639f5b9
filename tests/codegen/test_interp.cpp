// The IR of every library kernel, interpreted in float, against the native float kernel on
// many inputs: tracing, folding, hash-consing, hoisting and dead-code elimination must not
// change a single bit (NaN payloads aside). The interpreter evaluates the entry (inputs ->
// brume_<kernel> -> outputs), so the compute modules' interface is exercised too.
//
// Both sides come from the kernel's one description (brume/kernel.hpp): its inputs are drawn
// from the described domain (the description's cases first, extreme values mixed in), the
// native side is its evaluate on F = float with the reference media as external functions.
#include <doctest/doctest.h>

#include <algorithm>
#include <cstdlib>
#include <string>
#include <vector>

#include <brume/brume.hpp>

#include "brume/codegen/library.hpp"
#include "brume/codegen/reference_media.hpp"
#include "helpers.hpp"

using namespace codegen_test;

namespace {

/// The bits an entry input of type `t` holds for the record value x (ints carried exactly).
std::uint32_t input_bits(Type t, float x) {
    switch (t) {
        case Type::Int:
            return static_cast<std::uint32_t>(static_cast<std::int32_t>(x));
        case Type::UInt:
            return static_cast<std::uint32_t>(x);
        default:
            return float_bits(x);
    }
}

/// Whether the IR's output bits of type `t` equal the native value.
bool same_output(Type t, std::uint32_t got, long double want) {
    switch (t) {
        case Type::Float:
            return same_float(bits_float(got), static_cast<float>(want));
        case Type::Bool:
            return (got != 0) == (want != 0);
        case Type::Int:
            return static_cast<long double>(static_cast<std::int32_t>(got)) == want;
        case Type::UInt:
            return static_cast<long double>(got) == want;
    }
    return false;
}

std::string show(Type t, std::uint32_t bits) {
    return t == Type::Float ? format_float(bits_float(bits)) : std::to_string(bits);
}

/// Records for one kernel: the description's cases, then draws (extremes mixed in).
std::vector<std::vector<float>> records(const brume::kernel::description& d, const char* name) {
    std::vector<std::vector<float>> r = d.cases;
    // BRUME_LEAN_TESTS (the asan test preset): a quarter of the draws, still at least 40.
    const double draws = std::getenv("BRUME_LEAN_TESTS") ? 375.0 : 1500.0;
    const auto trials = static_cast<std::size_t>(std::max(40.0, draws / (d.cost * d.cost)));
    std::uint32_t seed = 12345;
    for (const char* c = name; *c; ++c) seed = seed * 31u + static_cast<unsigned char>(*c);
    brume::kernel::rng rng(seed);
    while (r.size() < trials) r.push_back(brume::kernel::draw_record(d, rng, 0.08));
    return r;
}

template <class K>
int check_kernel() {
    const brume::kernel::description d = K::describe();
    Module m;
    TracedKernel t = trace_kernel(m, K::name);
    define_reference_externs(m, find_kernel(K::name)->externs);
    Interpreter interp(m);
    const Function& entry = *t.entry;
    std::vector<Type> in_types, out_types;
    for (const Port& p : entry.params)
        for (int c = 0; c < p.shape.width; ++c) in_types.push_back(p.shape.type);
    for (const Port& p : entry.outputs)
        for (int c = 0; c < p.shape.width; ++c) out_types.push_back(p.shape.type);

    int mismatches = 0, ran = 0;
    for (const std::vector<float>& rec : records(d, K::name)) {
        if (mismatches >= 3) break;
        REQUIRE(rec.size() == in_types.size());
        std::vector<std::uint32_t> bits;
        for (std::size_t c = 0; c < rec.size(); ++c)
            bits.push_back(input_bits(in_types[c], rec[c]));
        const std::vector<std::uint32_t> got = interp.run(entry, bits);
        const std::vector<long double> want =
            brume::kernel::evaluate<float, K, brume::reference_media::externals>(
                std::vector<double>(rec.begin(), rec.end()));
        REQUIRE(got.size() == want.size());
        REQUIRE(got.size() == out_types.size());
        ++ran;
        for (std::size_t c = 0; c < got.size(); ++c)
            if (!same_output(out_types[c], got[c], want[c])) {
                ++mismatches;
                std::string in;
                for (float v : rec) in += format_float(v) + " ";
                FAIL_CHECK(K::name << " output " << c << ": IR " << show(out_types[c], got[c])
                                   << " native " << format_float(static_cast<float>(want[c]))
                                   << " at inputs " << in);
            }
    }
    return ran;
}

}  // namespace

TEST_CASE("interpreted IR equals the native float kernel bit for bit") {
    std::vector<std::string> covered;
    brume::all_kernels::for_each([&]<class K>() {
        INFO(K::name);
        CHECK(check_kernel<K>() >= 40);
        covered.emplace_back(K::name);
    });
    // Every kernel of the registry was compared.
    std::vector<std::string> registry;
    for (const KernelInfo& k : kernels()) registry.push_back(k.name);
    CHECK(covered == registry);
}
