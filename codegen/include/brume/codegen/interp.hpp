// brume/codegen/interp.hpp - evaluates traced IR in float, for testing the generator.
//
// Every node is evaluated with the same scalar semantics that constant folding uses (float
// arithmetic, math.hpp's definitions of min, max, mix, ...), loops run as the emitted `for`
// runs, a conditional evaluates only the branch taken, calls recurse into the callee. Comparing the interpreter with the native float
// instantiation of a kernel on many inputs checks that tracing, folding, hash-consing,
// hoisting and dead-code elimination preserved the kernel's meaning.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "ir.hpp"
#include "passes.hpp"

namespace brume::codegen {

class Interpreter {
public:
    explicit Interpreter(const Module& m);
    ~Interpreter();

    /// Evaluates an external function without a definition in the module: `args` and
    /// `results` are flattened value bits.
    std::function<void(const ExternDecl&, const std::uint32_t* args, std::uint32_t* results)>
        externs;
    /// Uniform values (bits), per module uniform, per component.
    std::vector<std::vector<std::uint32_t>> uniforms;
    /// The texels of a module sampler: width × height × depth texels (depth 1 for a 2D
    /// sampler), x fastest, each `components` floats (the sampler's count). TexelFetch reads
    /// a texel (out of range is an Error: GLSL leaves it undefined); TextureSample is
    /// brume::dense_grid_view::sample of the channel (the exact trilinear filter with
    /// CLAMP_TO_EDGE, or the weights rounded to `subtexel_bits` as a GPU's filter does).
    struct Texture {
        int width = 0, height = 1, depth = 1;
        std::vector<float> texels;
        int subtexel_bits = 0;
    };
    /// By sampler name; a sampler read without an entry here is an Error.
    std::map<std::string, Texture> textures;
    /// Stops with Error after this many node evaluations (0: no limit). Constant folding of
    /// calls uses a budget so that a huge constant loop count cannot stall tracing.
    std::uint64_t budget = 0;

    /// Runs a function (or entry) on flattened argument bits; returns flattened result bits.
    std::vector<std::uint32_t> run(const Function& fn, const std::vector<std::uint32_t>& args);

    /// Convenience for all-float interfaces.
    std::vector<float> run_floats(const Function& fn, const std::vector<float>& args);

private:
    struct Prepared;
    const Module& m_;
    std::vector<std::unique_ptr<Prepared>> cache_;
    std::uint64_t steps_ = 0;
    const Prepared& prepare(const Function& fn);
    using CallResults = std::unordered_map<std::uint32_t, std::vector<std::uint32_t>>;
    void eval_region(const Function& fn, const Prepared& p, std::uint32_t region,
                     std::vector<std::uint32_t>& v, const std::vector<std::uint32_t>& args,
                     CallResults& calls);
};

}  // namespace brume::codegen
