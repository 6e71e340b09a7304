// Running third-party code that may crash on hostile input (assimp, whose glTF readers abort,
// dereference NULL and overrun buffers on some malformed files) in a forked child process, so
// that its crash becomes an error for the caller instead of a signal that ends illum.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

namespace illum::io {

/// Bounds for the child: wall-clock seconds (alarm; 0 = none) and address space beyond what the
/// process already maps (RLIMIT_AS; 0 = none, and never under AddressSanitizer, whose shadow
/// memory needs terabytes of address space).
struct IsolationLimits {
    unsigned seconds = 0;
    uint64_t extra_address_space = 0;
};

/// How the child ended.
struct IsolatedResult {
    enum class Kind {
        Finished,   ///< `work` returned; `output` is what it returned
        Signalled,  ///< ended by `signal` (SIGSEGV, SIGABRT, ...)
        TimedOut,   ///< still running after the limit's seconds
        Exited,     ///< exited with `exit_status` without reporting (a sanitizer's report)
        NotRun,     ///< fork or pipe failed; `output` says why
    } kind = Kind::NotRun;
    std::string output;
    int signal = 0;
    int exit_status = 0;
};

/// Runs `work` in a forked child within `limits` and reports how it ended. The child does only
/// `work`, then _exit (no atexit handlers, no destructors of the parent's objects): `work` must
/// not use threads or thread pools that the parent started (fork copies only the calling
/// thread), and must catch its own exceptions. Waits for the child; safe to call while other
/// threads of the process run.
IsolatedResult run_isolated(const std::function<std::string()>& work,
                            const IsolationLimits& limits);

/// "SIGSEGV", "SIGABRT", ... (or "signal N").
std::string signal_name(int signal);

}  // namespace illum::io
