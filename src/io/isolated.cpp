#include "io/isolated.h"

#include "core/sanitizers.h"

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

namespace illum::io {
namespace {

/// The process's current virtual size (/proc/self/statm), 0 when unknown.
uint64_t mapped_bytes() {
    FILE* f = std::fopen("/proc/self/statm", "r");
    if (!f) return 0;
    unsigned long long pages = 0;
    int read = std::fscanf(f, "%llu", &pages);
    std::fclose(f);
    return read == 1 ? pages * static_cast<uint64_t>(sysconf(_SC_PAGESIZE)) : 0;
}

void write_all(int fd, const std::string& data) {
    for (size_t done = 0; done < data.size();) {
        ssize_t n = write(fd, data.data() + done, data.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) return;
        done += static_cast<size_t>(n);
    }
}

}  // namespace

std::string signal_name(int signal) {
    switch (signal) {
        case SIGSEGV: return "SIGSEGV";
        case SIGABRT: return "SIGABRT";
        case SIGBUS: return "SIGBUS";
        case SIGFPE: return "SIGFPE";
        case SIGILL: return "SIGILL";
        case SIGKILL: return "SIGKILL";
        case SIGTRAP: return "SIGTRAP";
        case SIGSYS: return "SIGSYS";
        case SIGINT: return "SIGINT";
        case SIGTERM: return "SIGTERM";
        default: return "signal " + std::to_string(signal);
    }
}

IsolatedResult run_isolated(const std::function<std::string()>& work,
                            const IsolationLimits& limits) {
    // Measured before fork: the child must not allocate more than it has to before `work`.
    uint64_t address_space = 0;
    if (limits.extra_address_space > 0 && !under_address_sanitizer) {
        if (uint64_t mapped = mapped_bytes()) address_space = mapped + limits.extra_address_space;
    }
    int fds[2];
    if (pipe(fds) != 0) return {IsolatedResult::Kind::NotRun, std::strerror(errno)};
    pid_t pid = fork();
    if (pid < 0) {
        int error = errno;
        close(fds[0]);
        close(fds[1]);
        return {IsolatedResult::Kind::NotRun, std::strerror(error)};
    }
    if (pid == 0) {
        close(fds[0]);
        // The bounds end the child by their signals' default actions, whatever the calling
        // thread blocked or the parent installed.
        std::signal(SIGALRM, SIG_DFL);
        std::signal(SIGXCPU, SIG_DFL);
        sigset_t set;
        sigemptyset(&set);
        sigaddset(&set, SIGALRM);
        sigaddset(&set, SIGXCPU);
        sigaddset(&set, SIGSEGV);
        sigaddset(&set, SIGABRT);
        sigprocmask(SIG_UNBLOCK, &set, nullptr);
        rlimit no_core{0, 0};  // a crash here is expected: no core file in the user's folder
        setrlimit(RLIMIT_CORE, &no_core);
        if (address_space > 0) {
            rlimit limit{address_space, address_space};
            setrlimit(RLIMIT_AS, &limit);
        }
        if (limits.seconds > 0) {
            rlimit cpu{limits.seconds, limits.seconds};
            setrlimit(RLIMIT_CPU, &cpu);
            alarm(limits.seconds);
        }
        std::string output = "R";  // a report, even of an empty result
        try {
            output += work();
        } catch (...) {
            _exit(2);
        }
        write_all(fds[1], output);
        _exit(0);
    }
    close(fds[1]);
    std::string output;
    char buffer[4096];
    for (;;) {
        ssize_t n = read(fds[0], buffer, sizeof buffer);
        if (n < 0 && errno == EINTR) continue;  // Ctrl-C's handler: the child goes on
        if (n <= 0) break;
        output.append(buffer, static_cast<size_t>(n));
    }
    close(fds[0]);
    int status = 0;
    while (waitpid(pid, &status, 0) < 0) {
        if (errno != EINTR) return {IsolatedResult::Kind::NotRun, std::strerror(errno)};
    }
    IsolatedResult result;
    if (WIFSIGNALED(status)) {
        int signal = WTERMSIG(status);
        result.kind = signal == SIGALRM || signal == SIGXCPU ? IsolatedResult::Kind::TimedOut
                                                             : IsolatedResult::Kind::Signalled;
        result.signal = signal;
    } else if (WIFEXITED(status) && WEXITSTATUS(status) == 0 && !output.empty()) {
        result.kind = IsolatedResult::Kind::Finished;
        result.output = output.substr(1);
    } else {
        result.kind = IsolatedResult::Kind::Exited;
        result.exit_status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    }
    return result;
}

}  // namespace illum::io
