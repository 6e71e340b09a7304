// io::run_isolated: what the child returns comes back; a crash, a hang or an exit without a
// report is told apart, and none of them ends the test process.
#include "io/isolated.h"

#include <gtest/gtest.h>

#include <csignal>
#include <string>
#include <unistd.h>

namespace illum::io {
namespace {

using Kind = IsolatedResult::Kind;

TEST(Isolated, WhatTheChildReturnsComesBack) {
    IsolatedResult r = run_isolated([] { return std::string(100000, 'x') + "end"; }, {10, 0});
    ASSERT_EQ(r.kind, Kind::Finished);
    EXPECT_EQ(r.output.size(), 100003u);  // more than a pipe's buffer
    EXPECT_EQ(r.output.substr(100000), "end");
    EXPECT_EQ(run_isolated([] { return std::string(); }, {}).kind, Kind::Finished);
}

TEST(Isolated, ACrashIsReportedWithItsSignal) {
    IsolatedResult r = run_isolated(
        []() -> std::string {
            std::raise(SIGSEGV);
            return "survived";
        },
        {10, 0});
#if defined(__SANITIZE_ADDRESS__)
    // AddressSanitizer catches SIGSEGV itself, reports and exits with status 1.
    EXPECT_EQ(r.kind, Kind::Exited);
#else
    EXPECT_EQ(r.kind, Kind::Signalled);
    EXPECT_EQ(r.signal, SIGSEGV);
#endif
    EXPECT_EQ(signal_name(SIGSEGV), "SIGSEGV");
    r = run_isolated([]() -> std::string { std::abort(); }, {10, 0});
    EXPECT_EQ(r.kind, Kind::Signalled);
    EXPECT_EQ(r.signal, SIGABRT);
}

TEST(Isolated, AHangEndsAtTheTimeLimit) {
    IsolatedResult r = run_isolated(
        []() -> std::string {
            for (;;) pause();
        },
        {1, 0});
    EXPECT_EQ(r.kind, Kind::TimedOut);
}

TEST(Isolated, AnExitWithoutAReportIsNotSuccess) {
    // What a sanitizer does after its report (exit status 1).
    IsolatedResult r = run_isolated([]() -> std::string { _exit(1); }, {10, 0});
    EXPECT_EQ(r.kind, Kind::Exited);
    EXPECT_EQ(r.exit_status, 1);
    r = run_isolated([]() -> std::string { throw 1; }, {10, 0});  // escaped exception
    EXPECT_EQ(r.kind, Kind::Exited);
}

TEST(Isolated, TheAddressSpaceLimitBoundsAllocations) {
#if defined(__SANITIZE_ADDRESS__)
    // ASan reserves terabytes of shadow memory, so the child gets no address-space limit there,
    // and the 8 GB below would really be written.
    GTEST_SKIP() << "no address-space limit under AddressSanitizer";
#endif
    IsolatedResult r = run_isolated(
        []() -> std::string {
            try {
                std::string big(size_t{8} << 30, 'x');
                return "allocated";
            } catch (const std::bad_alloc&) {
                return "bad_alloc";
            }
        },
        {30, uint64_t{256} << 20});
    ASSERT_EQ(r.kind, Kind::Finished);
    EXPECT_EQ(r.output, "bad_alloc");
}

}  // namespace
}  // namespace illum::io
