// brume/shader_kernels.hpp - BRUME_SHADER_KERNELS: a project's own kernels for the generator.
//
// In the project's kernel header, at namespace scope:
//     using shader_kernels = brume::kernel::list<my_medium, describe::my_pixel>;
//     BRUME_SHADER_KERNELS(shader_kernels);
// registers the list's described kernels (brume/kernel.hpp, as brume describes its own) and
// external definitions (`using external = brume::ext::density;` + `template <class F> static
// F evaluate(...)`) with the generator program that brume_add_shaders builds from the header
// (docs/codegen.md, "Your own kernels"). That program defines the macro before including the
// header; everywhere else, as here, it expands to nothing.
#pragma once

#include "kernel.hpp"

#ifndef BRUME_SHADER_KERNELS
#define BRUME_SHADER_KERNELS(...) static_assert(true, "")
#endif
