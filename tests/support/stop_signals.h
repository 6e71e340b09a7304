// For tests that send SIGINT / SIGTERM to a running `illum`: a signal sent before illum has
// installed its InterruptGuard (while the process starts or loads the scene) ends it by the
// default action, which is not what those tests are about.
#pragma once

#include <chrono>
#include <csignal>
#include <fstream>
#include <string>
#include <sys/types.h>
#include <sys/wait.h>
#include <thread>

namespace illum::test {

/// Whether the process has handlers for both SIGINT and SIGTERM (/proc/PID/status SigCgt).
inline bool catches_stop_signals(pid_t pid) {
    std::ifstream in("/proc/" + std::to_string(pid) + "/status");
    std::string line;
    while (std::getline(in, line)) {
        if (line.rfind("SigCgt:", 0) != 0) continue;
        unsigned long long mask = std::stoull(line.substr(7), nullptr, 16);
        auto bit = [](int sig) { return 1ULL << (sig - 1); };
        return (mask & bit(SIGINT)) != 0 && (mask & bit(SIGTERM)) != 0;
    }
    return false;
}

/// Waits (at most `limit` seconds) until the child `pid` catches SIGINT and SIGTERM; false if
/// it did not by then or has exited (it is not reaped: waitpid still sees it).
inline bool wait_until_catching_stop_signals(pid_t pid, double limit = 60.0) {
    auto start = std::chrono::steady_clock::now();
    while (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() <
           limit) {
        siginfo_t info{};
        if (waitid(P_PID, static_cast<id_t>(pid), &info, WEXITED | WNOHANG | WNOWAIT) == 0 &&
            info.si_pid == pid) {
            return false;  // ended already
        }
        if (catches_stop_signals(pid)) return true;
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    return false;
}

}  // namespace illum::test
