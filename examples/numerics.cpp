// brume-numerics: measured float and double error of every kernel of brume::all_kernels
// against long double.
//
// Usage: brume-numerics [--markdown | --update-doc FILE] [--reduced]
//   (no option)  the table, how the errors are measured, the worst input of each kernel and
//                the run time;
//   --markdown   only the Markdown table (docs/numerics.md holds it verbatim);
//   --update-doc FILE
//                rewrites FILE's generated parts from the measurement: the table between its
//                markers and each kernel section's "Measured (from the table)" line
//                (`--update-doc docs/numerics.md`; tests/test_numerics_doc.cpp holds the doc
//                to it);
//   --reduced    every kernel on its description's inputs only, without the extra samples
//                (a quick check that every kernel runs without a bad sample; its figures are
//                not the ones docs/numerics.md quotes).
// The measurement itself lives in brume/conformance/numerics.hpp, shared with
// tests/test_numerics_doc.cpp, which checks the doc's figures against a fresh run.
#include <brume/conformance/numerics.hpp>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace {

/// Rewrites `path` with the generated parts of `rows` (brume_numerics::updated_doc), through a
/// temporary file and a rename: whole or not at all.
void update_doc(const std::filesystem::path& path,
                const std::vector<brume_numerics::kernel_report>& rows) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error(path.string() + ": cannot be read");
    const std::string doc((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string text = brume_numerics::updated_doc(doc, rows);
    const std::filesystem::path tmp = path.string() + ".tmp";
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        out << text;
        if (!out.flush()) throw std::runtime_error(tmp.string() + ": cannot be written");
    }
    std::filesystem::rename(tmp, path);
}

}  // namespace

int main(int argc, char** argv) {
    bool markdown = false, reduced = false;
    std::string doc;
    for (int i = 1; i < argc; ++i) {
        if (std::strcmp(argv[i], "--markdown") == 0) {
            markdown = true;
        } else if (std::strcmp(argv[i], "--reduced") == 0) {
            reduced = true;
        } else if (std::strcmp(argv[i], "--update-doc") == 0 && i + 1 < argc &&
                   argv[i + 1][0] != '\0') {
            doc = argv[++i];
        } else {
            std::fprintf(stderr,
                         "%s: unknown option or missing value '%s'; valid: --markdown, "
                         "--update-doc FILE, --reduced\n",
                         argv[0], argv[i]);
            return 2;
        }
    }
    if (!doc.empty() && reduced) {
        std::fprintf(stderr, "%s: --update-doc writes the full measurement; --reduced is not it\n",
                     argv[0]);
        return 2;
    }

    const auto start = std::chrono::steady_clock::now();
    const auto rows = brume_numerics::measure_all(!reduced);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

    long bad = 0;
    for (const auto& r : rows) bad += r.as_float.bad + r.as_double.bad;

    if (!doc.empty()) {
        if (bad != 0) {
            std::fprintf(stderr, "%s: %ld bad samples; %s is left as it was\n", argv[0], bad,
                         doc.c_str());
            return 1;
        }
        try {
            update_doc(doc, rows);
        } catch (const std::exception& e) {
            std::fprintf(stderr, "%s: %s: %s\n", argv[0], doc.c_str(), e.what());
            return 2;
        }
        std::printf("brume-numerics: updated the table and the measured lines of %s\n",
                    doc.c_str());
        return 0;
    }
    if (markdown) {
        std::fputs(brume_numerics::markdown_table(rows).c_str(), stdout);
        return bad == 0 ? 0 : 1;
    }

    std::puts("# brume kernel error against long double\n");
    std::puts(
        "Each kernel is evaluated in float (and in double) on deterministic samples of its domain "
        "and");
    std::puts(
        "compared with a long-double reference evaluated on the same inputs. rel: |f - r| / "
        "max(|r|, N),");
    std::puts(
        "N the smallest normal; ulp: |f - fl(r)| / ulp(fl(r)), fl(r) the reference rounded to the "
        "type.");
    std::puts("Vectors: relative to the largest reference component; sample_hg, value_noise and");
    std::puts("cloud_density: absolute, ulp of 1; bool, int and uint outputs: exact.");
    std::puts("Figures are rounded up to two digits.\n");
    std::fputs(brume_numerics::markdown_table(rows).c_str(), stdout);
    std::puts("\n## Worst inputs (largest relative error)\n");
    auto worst = [](const brume_numerics::stats& s) {
        if (s.max_rel == 0) return std::string("no error on any sample");
        return s.worst.empty() ? std::string("(no inputs)") : s.worst;
    };
    for (const auto& r : rows) {
        std::printf("- %s\n  - float:  %s\n  - double: %s\n", r.kernel.c_str(),
                    worst(r.as_float).c_str(), worst(r.as_double).c_str());
        if (r.as_float.bad)
            std::printf("  - BAD float samples: %ld, first: %s\n", r.as_float.bad,
                        r.as_float.first_bad.c_str());
        if (r.as_double.bad)
            std::printf("  - BAD double samples: %ld, first: %s\n", r.as_double.bad,
                        r.as_double.first_bad.c_str());
    }
    std::printf("\nbad samples (non-finite, out of range, exact output mismatch): %ld\n", bad);
    std::printf("measured in %.3f s\n", seconds);
    return bad == 0 ? 0 : 1;
}
