// Output files (image_io.h: write_file_atomically): the one place that writes a file's bytes.
//
// - A regular file (or a new name) is replaced atomically: the bytes go to a temporary file in
//   the target's folder, which is fsynced, renamed over the target, and the folder fsynced, so
//   that a failure, a kill or a power cut leaves the old file or the new one, never a mix. The
//   temporary is an unnamed O_TMPFILE where the file system has them (nothing is left behind
//   by a kill, SIGKILL included), given a short name (".illum-XXXXXX.tmp", within NAME_MAX
//   whatever the target's name) only just before the rename; elsewhere a file of that name.
// - A symbolic link is written through: the chain of links is followed and its last name is
//   replaced, beside the file it names; the link stays.
// - A FIFO, character device or socket (/dev/null, /dev/stdout, a named pipe, a terminal) is
//   written straight into, appending, as a shell redirection does: renaming over it would
//   replace the node with a regular file. So is any path that leads through /proc or /dev/fd
//   (/dev/stdout when stdout is a file): only the kernel can follow those links.
#include "io/file_write.h"

#include "core/error.h"

#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <optional>
#include <random>
#include <string>
#include <sys/stat.h>
#include <unistd.h>
#include <vector>

namespace illum::io {

namespace fs = std::filesystem;

namespace {

[[noreturn]] void fail(const fs::path& path, const std::string& reason) {
    throw IoError("cannot write '" + path.string() + "': " + reason);
}

/// Writes every part; returns 0 or the errno of the failure (EFBIG past `ulimit -f`, as the
/// command-line tool ignores SIGXFSZ; ENOSPC; EPIPE, as it ignores SIGPIPE).
int write_all(int fd, std::span<const std::span<const unsigned char>> parts) {
    for (std::span<const unsigned char> part : parts) {
        size_t done = 0;
        while (done < part.size()) {
            ssize_t n = ::write(fd, part.data() + done, part.size() - done);
            if (n < 0) {
                if (errno == EINTR) continue;
                return errno;
            }
            done += static_cast<size_t>(n);
        }
    }
    return 0;
}

bool through_magic_links(const std::string& p) {
    return p.starts_with("/proc/") || p.starts_with("/dev/fd/");
}

/// The last name of the chain of symbolic links that starts at `path` (`path` itself if it is
/// not a link; a link's relative target is taken from the link's folder), or nullopt when the
/// chain leads through /proc or /dev/fd.
std::optional<fs::path> resolve_links(const fs::path& path) {
    fs::path p = path;
    for (int hop = 0; hop <= 40; ++hop) {  // 40: the kernel's own limit (ELOOP)
        if (through_magic_links(p.string())) return std::nullopt;
        struct stat st {};
        if (::lstat(p.c_str(), &st) != 0 || !S_ISLNK(st.st_mode)) return p;
        std::vector<char> buffer(PATH_MAX);
        ssize_t n = ::readlink(p.c_str(), buffer.data(), buffer.size());
        if (n < 0) fail(path, std::strerror(errno));
        fs::path target(std::string(buffer.data(), static_cast<size_t>(n)));
        p = target.is_absolute() ? target : p.parent_path() / target;
    }
    fail(path, std::strerror(ELOOP));
}

void write_straight(const fs::path& path, std::span<const std::span<const unsigned char>> parts) {
    // O_APPEND: through /dev/stdout into a file the shell opened with >>, add to it.
    int fd = ::open(path.c_str(), O_WRONLY | O_APPEND | O_NOCTTY | O_CLOEXEC);
    if (fd < 0) fail(path, std::strerror(errno));
    int err = write_all(fd, parts);
    if (::close(fd) != 0 && err == 0 && errno != EINTR) err = errno;
    if (err != 0) fail(path, std::strerror(err));
}

std::string temporary_name() {
    static const char letters[] = "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789";
    thread_local std::mt19937_64 rng(std::random_device{}());
    std::string name = ".illum-";
    for (int i = 0; i < 6; ++i) name += letters[rng() % (sizeof letters - 1)];
    return name + ".tmp";
}

/// Best effort: makes the rename itself durable. The file is already in place when this runs,
/// so a failure here is not reported.
void sync_folder(const fs::path& dir) {
    int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) return;
    ::fsync(fd);
    ::close(fd);
}

void write_replacing(const fs::path& path, const fs::path& target, std::optional<mode_t> mode,
                     std::span<const std::span<const unsigned char>> parts) {
    fs::path dir = target.parent_path();
    if (dir.empty()) dir = ".";
    std::string tmp;  // the temporary's name, once it has one
    auto abandon = [&](int fd, int err) {
        ::close(fd);
        if (!tmp.empty()) ::unlink(tmp.c_str());
        fail(path, std::strerror(err));
    };
    auto write_and_sync = [&](int fd) {
        // A replaced file keeps its permissions; a new one gets 0666 less the umask (open's).
        if (mode && ::fchmod(fd, *mode) != 0) abandon(fd, errno);
        if (int err = write_all(fd, parts); err != 0) abandon(fd, err);
        if (::fsync(fd) != 0) abandon(fd, errno);
    };

    int fd = ::open(dir.c_str(), O_TMPFILE | O_WRONLY | O_CLOEXEC, 0666);
    if (fd >= 0) {
        write_and_sync(fd);
        std::string self = "/proc/self/fd/" + std::to_string(fd);
        for (int attempt = 0; attempt < 100; ++attempt) {
            tmp = (dir / temporary_name()).string();
            if (::linkat(AT_FDCWD, self.c_str(), AT_FDCWD, tmp.c_str(), AT_SYMLINK_FOLLOW) == 0)
                break;
            tmp.clear();
            if (errno != EEXIST) break;
        }
        if (tmp.empty()) {  // no /proc, or the file system cannot link it: a named temporary
            ::close(fd);
            fd = -1;
        }
    }
    if (fd < 0) {
        for (int attempt = 0; attempt < 100 && fd < 0; ++attempt) {
            tmp = (dir / temporary_name()).string();
            fd = ::open(tmp.c_str(), O_CREAT | O_EXCL | O_WRONLY | O_CLOEXEC, 0666);
            if (fd < 0 && errno != EEXIST) break;
        }
        if (fd < 0) fail(path, std::strerror(errno));
        write_and_sync(fd);
    }
    // close() can report a delayed write error (NFS, quota): check it too.
    if (::close(fd) != 0 && errno != EINTR) {
        int err = errno;
        ::unlink(tmp.c_str());
        fail(path, std::strerror(err));
    }
    if (::rename(tmp.c_str(), target.c_str()) != 0) {
        int err = errno;
        ::unlink(tmp.c_str());
        fail(path, std::strerror(err));
    }
    sync_folder(dir);
}

}  // namespace

void write_file_atomically(const fs::path& path,
                           std::span<const std::span<const unsigned char>> parts) {
    struct stat st {};
    bool exists = ::stat(path.c_str(), &st) == 0;  // follows the links
    if (exists && S_ISDIR(st.st_mode)) fail(path, "it is a folder");
    std::optional<fs::path> target = resolve_links(path);
    if (!target || (exists && !S_ISREG(st.st_mode))) {
        write_straight(path, parts);
        return;
    }
    std::optional<mode_t> mode;
    if (exists) mode = st.st_mode & 0777;
    write_replacing(path, *target, mode, parts);
}

void write_file_atomically(const fs::path& path, const std::vector<unsigned char>& bytes) {
    std::span<const unsigned char> part(bytes);
    write_file_atomically(path, std::span<const std::span<const unsigned char>>(&part, 1));
}

bool writes_straight(const fs::path& path) {
    if (!resolve_links(path)) return true;
    struct stat st {};
    return ::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode) && !S_ISDIR(st.st_mode);
}

}  // namespace illum::io
