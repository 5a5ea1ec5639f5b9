// adapters.cpp - every public kernel as the conformance check evaluates it (adapter.hpp).
//
// One adapter per kernel description (brume::all_kernels, include/brume/kernels.hpp), in
// registry order: the domains, extreme values, cases and evaluation live with the kernel in
// its header (brume/kernel.hpp), the tolerance too (tolerances.hpp reads it from there).
#include <brume/brume.hpp>

#include "brume/conformance/adapter.hpp"

namespace brume::conformance {

const std::vector<adapter>& adapters() {
    static const std::vector<adapter> v = [] {
        std::vector<adapter> list;
        all_kernels::for_each([&]<class K>() { list.push_back(make_adapter<K>()); });
        return list;
    }();
    return v;
}

}  // namespace brume::conformance
