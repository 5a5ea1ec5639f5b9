// Loading the system's Vulkan loader, EGL and GLES libraries at run time (dlopen), so that a
// machine without them gets a gpu::error of kind `unavailable` instead of a program that does
// not start. The libraries stay loaded until the process ends: unloading GL or Vulkan drivers
// while their threads or atexit handlers still exist is asking for trouble, and keeping them
// mapped lets LeakSanitizer name the Mesa module in its reports (see tests/runtime/lsan.supp).
#pragma once

#include <dlfcn.h>
#include <link.h>

#include <cstring>
#include <vector>

#include <initializer_list>
#include <string>

namespace brume::gpu::detail {

// dlopen() the first of `names` that loads; on failure returns null and describes every
// attempt in `why`.
inline void* open_library(std::initializer_list<const char*> names, std::string& why) {
    for (const char* name : names) {
        if (void* h = ::dlopen(name, RTLD_NOW | RTLD_LOCAL)) return h;
        const char* e = ::dlerror();
        if (!why.empty()) why += "; ";
        why += e ? e : name;
    }
    return nullptr;
}

/// Marks every loaded library whose file name contains `part` as never to be unloaded
/// (RTLD_NOLOAD | RTLD_NODELETE: a library already mapped stays mapped through its dlclose).
/// For the drivers a loader opens on its own (the Vulkan ICDs, libvulkan_*.so): Mesa 22.3.6's
/// lavapipe keeps a 128-byte allocation in its globals, which the loader's dlclose at
/// vkDestroyInstance unmaps, so LeakSanitizer reported it at exit as a leak in "<unknown
/// module>" that no suppression can name (seen on a fresh Debian 12 with its security updates).
inline void keep_loaded(const char* part);

template <class F>
F symbol(void* library, const char* name) {
    return reinterpret_cast<F>(::dlsym(library, name));
}

inline void keep_loaded(const char* part) {
    struct search {
        const char* part;
        std::vector<std::string> names;
    } found{part, {}};
    ::dl_iterate_phdr(
        [](dl_phdr_info* info, std::size_t, void* data) {
            auto* f = static_cast<search*>(data);
            if (info->dlpi_name && std::strstr(info->dlpi_name, f->part))
                f->names.emplace_back(info->dlpi_name);
            return 0;
        },
        &found);
    for (const std::string& name : found.names)
        (void)::dlopen(name.c_str(),
                       RTLD_NOW | RTLD_NOLOAD | RTLD_NODELETE);  // a reference kept for ever
}

}  // namespace brume::gpu::detail
