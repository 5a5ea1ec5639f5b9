// symbolic.cpp - function scopes and entries for tracing.
#include "brume/codegen/symbolic.hpp"

#include <set>

namespace brume::codegen {

namespace detail {

std::string shape_key(Shape s) { return glsl_type(s); }
std::string port_key(const Module& m, const Port& p) { return glsl_type(m, p); }

FunctionScope::FunctionScope(Module& m, const char* name, std::string key,
                             std::vector<std::string> names)
    : module_(m), fn_(&m.create(name, std::move(key))), names_(std::move(names)) {
    std::set<std::string> seen;
    for (const std::string& n : names_)
        if (!seen.insert(n).second)
            throw Error("function 'brume_" + std::string(name) + "': parameter name '" + n +
                        "' is used twice");
    builder::push(Frame{&m, fn_, 0});
}

FunctionScope::~FunctionScope() {
    if (!done_) builder::pop();
}

std::vector<std::uint32_t> FunctionScope::param(Port p) {
    const auto k = static_cast<std::uint32_t>(fn_->params.size());
    p.name = k < names_.size() ? names_[k] : "arg" + std::to_string(k);
    const std::vector<Type> types = module_.component_types(p);
    fn_->params.push_back(std::move(p));
    std::vector<std::uint32_t> comps;
    for (std::uint32_t c = 0; c < types.size(); ++c)
        comps.push_back(builder::make(Op::Param, types[c], {}, k, c));
    return comps;
}

Function& FunctionScope::finish(std::vector<Port> ports, const std::vector<std::uint32_t>& flat) {
    if (flat_size(ports) != flat.size())
        throw Error("internal: result size mismatch in 'brume_" + fn_->name + "'");
    const std::size_t nparams = fn_->params.size();
    for (std::size_t k = 0; k < ports.size(); ++k) {
        std::string name;
        if (k > 0)
            name = nparams + k - 1 < names_.size() ? names_[nparams + k - 1]
                                                   : "out" + std::to_string(k);
        ports[k].name = std::move(name);
        fn_->outputs.push_back(std::move(ports[k]));
    }
    fn_->results = flat;
    builder::pop();
    done_ = true;
    module_.order.push_back(fn_->id);
    return *fn_;
}

}  // namespace detail

Entry::Entry(Module& m, std::string name) : module_(m), fn_(&m.create(std::move(name), "")) {
    fn_->entry = true;
    builder::push(Frame{&m, fn_, 0});
}

Entry::~Entry() {
    if (open_) builder::pop();
}

Function& Entry::finish() {
    if (open_) {
        if (builder::current().fn != fn_)
            throw Error("internal: entry closed while another function is traced");
        builder::pop();
        open_ = false;
    }
    return *fn_;
}

}  // namespace brume::codegen
