// emit_detail.hpp - what the shader-entry wrappers (emit_entry.cpp) use of the function printer
// (emit_function.cpp). Internal to brume_codegen.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "brume/codegen/emit.hpp"
#include "brume/codegen/ir.hpp"
#include "brume/codegen/passes.hpp"

namespace brume::codegen::emit_detail {

inline char swizzle_letter(std::uint32_t c) { return "xyzw"[c & 3u]; }

/// `lines` as `// ` comments (an empty line as `//`), each prefixed with `pad`.
std::string comment_block(const std::vector<std::string>& lines, const std::string& pad = "");

/// Functions to emit for `roots`, plus the definitions of the externs they use when
/// `with_definitions`; and the externs still needing a prototype.
struct Closure {
    std::vector<std::uint32_t> functions;
    Uses uses;
};
Closure closure(const Module& m, std::vector<std::uint32_t> roots, bool with_definitions);

/// Tables, extern prototypes and function definitions of `c` (entries are never written here).
std::string library_body(const Module& m, const Closure& c, const LibraryOptions& opts,
                         bool skip_entries);

/// The body of main() for an entry: locals for the inputs, the traced statements, the outputs.
struct EntryText {
    std::vector<std::string> input_names;
    std::string statements;
    std::vector<std::string> outputs;  // per flat output component
};
EntryText entry_text(const Module& m, const Function& entry, int indent);

}  // namespace brume::codegen::emit_detail
