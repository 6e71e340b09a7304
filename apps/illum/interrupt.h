// Ctrl-C (SIGINT) and SIGTERM for the `illum` command: while a render runs, either signal
// asks it to stop at the next safe point (whole samples only), write what it has and exit
// with exit_interrupted. A second signal ends the process at once, as usual.
#pragma once

#include <csignal>
#include <stdexcept>
#include <string>

namespace illum::cli {

/// Exit code of a render stopped by SIGINT or SIGTERM whose partial result was written.
inline constexpr int exit_interrupted = 3;

/// Installs the SIGINT and SIGTERM handlers for its lifetime and restores the previous ones.
class InterruptGuard {
public:
    InterruptGuard();
    ~InterruptGuard();
    InterruptGuard(const InterruptGuard&) = delete;
    InterruptGuard& operator=(const InterruptGuard&) = delete;

    /// The flag the renderers poll (non-zero once a signal arrived): the signal's number.
    static const volatile std::sig_atomic_t* flag();
    /// The signal that arrived (SIGINT, SIGTERM), or 0.
    static int signal_number();

private:
    struct sigaction m_previous_int {};
    struct sigaction m_previous_term {};
};

/// Thrown by a command after it wrote the partial result of an interrupted render: main()
/// prints what() and exits with exit_interrupted.
class Interrupted : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// "SIGINT" / "SIGTERM" / "signal N".
std::string signal_name(int signal_number);

}  // namespace illum::cli
