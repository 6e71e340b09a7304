#include "io/file_buffer.h"

#include "core/error.h"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <sys/stat.h>

namespace illum::io {

namespace {

constexpr size_t block_bytes = size_t{1} << 20;

/// The size of a regular file, or nothing (a pipe, a device).
std::optional<uint64_t> size_of(std::FILE* file) {
    struct stat info {};
    if (fstat(fileno(file), &info) != 0 || !S_ISREG(info.st_mode)) return std::nullopt;
    return static_cast<uint64_t>(info.st_size);
}

}  // namespace

FileBuffer::FileBuffer(std::FILE* file, std::string_view kind, const std::string& shown,
                       size_t max_line_bytes, std::optional<uint64_t> file_size)
    : m_file(file), m_kind(kind), m_shown(shown), m_max_line_bytes(max_line_bytes) {
    if (!file_size) file_size = size_of(file);
    m_file_size = file_size.value_or(0);
    m_buffer.resize(
        file_size ? static_cast<size_t>(std::clamp<uint64_t>(*file_size + 1, 4096, block_bytes))
                  : block_bytes);
    m_pos = m_end = m_buffer.data();
}

FileBuffer::FileBuffer(std::string text, std::string_view kind, const std::string& shown,
                       size_t max_line_bytes)
    : m_kind(kind),
      m_shown(shown),
      m_max_line_bytes(max_line_bytes),
      m_file_size(text.size()),
      m_buffer(text.begin(), text.end()),
      m_eof(true) {
    m_pos = m_buffer.data();
    m_end = m_pos + m_buffer.size();
}

bool FileBuffer::next_line(std::string_view& line) {
    size_t scanned = 0;
    for (;;) {
        const void* nl = available() > scanned
                             ? std::memchr(m_pos + scanned, '\n', available() - scanned)
                             : nullptr;
        if (nl) {
            const char* end = static_cast<const char*>(nl);
            line = std::string_view(m_pos, static_cast<size_t>(end - m_pos));
            m_pos = end + 1;
            break;
        }
        scanned = available();
        if (m_eof || !refill(available() + 1, true)) {
            if (available() == 0) return false;
            line = std::string_view(m_pos, available());  // the last line, without "\n"
            m_pos = m_end;
            break;
        }
    }
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    ++m_lines;
    return true;
}

bool FileBuffer::skip(uint64_t n) {
    if (n <= available()) {
        m_pos += n;
        return true;
    }
    uint64_t target = offset() + n;
    if (target > m_file_size) return false;
    if (m_file == nullptr) return false;
    if (fseeko(m_file, static_cast<off_t>(target), SEEK_SET) != 0) read_failed();
    m_buffer_offset = target;
    m_pos = m_end = m_buffer.data();
    m_eof = false;
    return true;
}

bool FileBuffer::refill(size_t n, bool line) {
    if (m_eof) return false;
    if (n > m_max_line_bytes) {
        if (line) {
            throw IoError(fmt::format("{} file \"{}\": line {} is longer than {} MiB", m_kind,
                                      m_shown, m_lines + 1, m_max_line_bytes >> 20));
        }
        throw IoError(fmt::format("{} file \"{}\": an element at byte {} is longer than {} MiB",
                                  m_kind, m_shown, offset(), m_max_line_bytes >> 20));
    }
    size_t have = available();
    m_buffer_offset = offset();
    if (have > 0 && m_pos != m_buffer.data()) std::memmove(m_buffer.data(), m_pos, have);
    // Grown for a long line or element, and before a partial one fills more than half of it
    // (each refill then reads at least as much as it moves).
    if (n > m_buffer.size() || 2 * have > m_buffer.size()) {
        m_buffer.resize(std::min(m_max_line_bytes, std::max(n, 2 * m_buffer.size())));
    }
    m_pos = m_buffer.data();
    m_end = m_pos + have;
    while (!m_eof && available() < n) {
        size_t space = m_buffer.size() - have;
        size_t got = std::fread(m_buffer.data() + have, 1, space, m_file);
        if (got < space) {
            if (std::ferror(m_file)) read_failed();
            m_eof = true;
        }
        have += got;
        m_end = m_pos + have;
    }
    return available() >= n;
}

void FileBuffer::read_failed() const {
    throw IoError(
        fmt::format("cannot read {} file \"{}\": {}", m_kind, m_shown, std::strerror(errno)));
}

}  // namespace illum::io
