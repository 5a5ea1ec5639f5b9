// batch.cpp - batches of kernel inputs (adapter.hpp); the draws are brume/kernel.hpp's.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "brume/conformance/adapter.hpp"

namespace brume::conformance {

std::size_t record_floats(const adapter& a) {
    std::size_t n = 0;
    for (const param& p : a.params) n += static_cast<std::size_t>(p.width);
    return n;
}

const adapter* find_adapter(const std::vector<adapter>& list, const std::string& kernel) {
    for (const adapter& a : list)
        if (a.kernel == kernel) return &a;
    return nullptr;
}

namespace {

/// FNV-1a of the kernel name, so that every kernel gets its own stream for one seed.
std::uint32_t name_hash(const std::string& s) {
    std::uint32_t h = 2166136261u;
    for (unsigned char c : s) h = (h ^ c) * 16777619u;
    return h;
}

}  // namespace

batch make_batch(const adapter& a, std::size_t n, std::uint32_t seed) {
    batch b;
    b.n_in = record_floats(a);
    rng r(name_hash(a.kernel) ^ (seed * 2654435761u));

    auto draw_record = [&] {
        std::vector<float> rec;
        rec.reserve(b.n_in);
        for (const param& p : a.params) {
            std::vector<float> v = p.draw(r);
            if (v.size() != static_cast<std::size_t>(p.width))
                throw std::logic_error("adapter " + a.kernel + ": parameter " + p.name +
                                       " drew the wrong number of floats");
            rec.insert(rec.end(), v.begin(), v.end());
        }
        return rec;
    };
    auto push = [&](std::vector<float> rec, bool constrained) {
        if (constrained && a.constrain) a.constrain(rec);
        if (rec.size() != b.n_in)
            throw std::logic_error("adapter " + a.kernel + ": a record has " +
                                   std::to_string(rec.size()) + " floats, the parameters " +
                                   std::to_string(b.n_in));
        b.inputs.insert(b.inputs.end(), rec.begin(), rec.end());
        ++b.records;
    };

    // 1. Explicit cases, as written.
    for (const auto& c : a.cases) push(c, false);

    // 2. Each parameter's extremes, the other parameters drawn.
    std::size_t offset = 0;
    std::vector<std::size_t> offsets;
    for (const param& p : a.params) {
        offsets.push_back(offset);
        for (const auto& x : p.extremes) {
            std::vector<float> rec = draw_record();
            std::copy(x.begin(), x.end(), rec.begin() + static_cast<std::ptrdiff_t>(offset));
            push(std::move(rec), true);
        }
        offset += static_cast<std::size_t>(p.width);
    }

    // 3. Every combination of extremes, when there are few. Parameters with one extreme value
    // are drawn here (step 2 holds that value): pinning them would make every combination,
    // often the bulk of the batch, share it (σa = σs = 0, say, a march with nothing to march).
    auto combined = [](const param& p) { return p.extremes.size() >= 2; };
    std::size_t combos = 1;
    std::size_t varying = 0;
    for (const param& p : a.params)
        if (combined(p)) {
            combos *= p.extremes.size();
            ++varying;
            if (combos > 512) break;
        }
    if (varying >= 2 && combos <= 512) {
        for (std::size_t k = 0; k < combos; ++k) {
            std::vector<float> rec = draw_record();
            std::size_t rest = k;
            for (std::size_t i = 0; i < a.params.size(); ++i) {
                const param& p = a.params[i];
                if (!combined(p)) continue;
                const auto& x = p.extremes[rest % p.extremes.size()];
                rest /= p.extremes.size();
                std::copy(x.begin(), x.end(),
                          rec.begin() + static_cast<std::ptrdiff_t>(offsets[i]));
            }
            push(std::move(rec), true);
        }
    }

    // 4. Draws within the domain: up to n / cost records in all, and at least a quarter of
    // that however many cases and extremes came before.
    const double scaled = static_cast<double>(n) / (a.cost > 0 ? a.cost : 1.0);
    const auto wanted = static_cast<std::size_t>(std::ceil(scaled));
    const std::size_t target =
        b.records + std::max(wanted > b.records ? wanted - b.records : 0, (wanted + 3) / 4);
    while (b.records < target) push(draw_record(), true);
    if (b.records == 0) push({}, false);  // a kernel without parameters still runs once
    return b;
}

}  // namespace brume::conformance
