// brume_shader_driver.cpp - the generator program brume_add_shaders builds for a project's own
// kernels (docs/codegen.md, "Your own kernels"). Installed with brume's package; compiled at the
// project's build time with BRUME_SHADER_DRIVER_INCLUDES naming a generated file that includes
// the project's kernel headers, and linked to brume::codegen.
//
// Each BRUME_SHADER_KERNELS(list) in those headers registers the list's elements before main
// runs: described kernels (brume/kernel.hpp's kernel_description, as brume describes its own)
// and definitions of external functions (a struct with `using external = brume::ext::density;`
// and `template <class F> static F evaluate(...)`). Outside this program the macro expands to
// nothing (brume/shader_kernels.hpp), so the same headers serve the project's native code.
#include <exception>
#include <iostream>
#include <vector>

#include <brume/codegen/describe_trace.hpp>
#include <brume/codegen/embed.hpp>

namespace brume_shader_driver {
/// The registrations of the headers, run by main (where an error can be reported).
inline std::vector<void (*)()>& registrations() {
    static std::vector<void (*)()> r;
    return r;
}
inline bool add(void (*f)()) {
    registrations().push_back(f);
    return true;
}
}  // namespace brume_shader_driver

#define BRUME_SHADER_KERNELS_CAT2(a, b) a##b
#define BRUME_SHADER_KERNELS_CAT(a, b) BRUME_SHADER_KERNELS_CAT2(a, b)
#define BRUME_SHADER_KERNELS(...)                                                                 \
    [[maybe_unused]] static const bool BRUME_SHADER_KERNELS_CAT(brume_registered_, __COUNTER__) = \
        ::brume_shader_driver::add(&::brume::codegen::register_list<__VA_ARGS__>)

#include BRUME_SHADER_DRIVER_INCLUDES

int main(int argc, char** argv) {
    try {
        for (void (*f)() : brume_shader_driver::registrations()) f();
    } catch (const std::exception& e) {
        std::cerr << argv[0] << ": error: " << e.what() << "\n";
        return 2;
    }
    return brume::codegen::embed::run_generator(argc, argv);
}
