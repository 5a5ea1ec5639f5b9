// The one translation unit that holds doctest's runner; every test executable links it
// (brume_doctest_main, cmake/BrumeTesting.cmake).
//
// A run that selects no test case fails. CTest runs each test case by name
// (`--test-case=NAME`), and doctest treats a name that matches nothing as a run with nothing to
// fail: a case whose name CMake's discovery split (a ';' in it) or a filter that no longer
// matches would pass without running. Listing queries (--list-test-cases, ...) are not runs.
#define DOCTEST_CONFIG_IMPLEMENT
#include <doctest/doctest.h>

#include <cstdio>

namespace {

unsigned selected_cases = 0;
bool run_ended = false;

/// Records how many test cases passed the filters; reports nothing itself.
struct selection_listener : doctest::IReporter {
    explicit selection_listener(const doctest::ContextOptions&) {}
    void report_query(const doctest::QueryData&) override {}
    void test_run_start() override {}
    void test_run_end(const doctest::TestRunStats& stats) override {
        selected_cases = stats.numTestCasesPassingFilters;
        run_ended = true;
    }
    void test_case_start(const doctest::TestCaseData&) override {}
    void test_case_reenter(const doctest::TestCaseData&) override {}
    void test_case_end(const doctest::CurrentTestCaseStats&) override {}
    void test_case_exception(const doctest::TestCaseException&) override {}
    void subcase_start(const doctest::SubcaseSignature&) override {}
    void subcase_end() override {}
    void log_assert(const doctest::AssertData&) override {}
    void log_message(const doctest::MessageData&) override {}
    void test_case_skipped(const doctest::TestCaseData&) override {}
};

}  // namespace

DOCTEST_REGISTER_LISTENER("brume_selection", 1, selection_listener);

int main(int argc, char** argv) {
    doctest::Context context(argc, argv);
    const int result = context.run();
    if (context.shouldExit() || !run_ended) return result;  // a query, --help, --version
    if (result == 0 && selected_cases == 0) {
        std::fprintf(stderr,
                     "doctest: no test case matches the filters given, so nothing was tested; "
                     "a test that runs nothing must not pass (check the name: CTest passes it "
                     "as --test-case)\n");
        return 1;
    }
    return result;
}
