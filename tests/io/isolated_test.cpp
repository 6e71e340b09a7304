// io::run_isolated: what the child returns comes back; a crash, a hang or an exit without a
// report is told apart, and none of them ends the test process.
#include <gtest/gtest.h>

#include <unistd.h>

#include <csignal>
#include <string>

#include "io/isolated.h"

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
    EXPECT_EQ(r.kind, Kind::Signalled);
    EXPECT_EQ(r.signal, SIGSEGV);
    EXPECT_EQ(signal_name(r.signal), "SIGSEGV");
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
#if !defined(__SANITIZE_ADDRESS__)
    EXPECT_EQ(r.output, "bad_alloc");
#endif
}

}  // namespace
}  // namespace illum::io
