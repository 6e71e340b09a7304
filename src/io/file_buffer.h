// A file read front to back through one buffer: the line reader (and, for binary PLY, the
// byte reader) shared by illum's own OBJ, MTL and PLY readers. The buffer is a block of about a
// MiB (a small file gets one of its own size: a MiB of zeroed memory per file is most of the
// cost of reading thousands of small files), and grows beyond it only for a longer line or
// binary element, up to a limit past which the file is taken as broken.
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace illum::io {

class FileBuffer {
public:
    /// `kind` ("OBJ", "MTL", "PLY") and `shown` name the file in errors; `shown` must outlive
    /// the buffer. `max_line_bytes`: the longest line or element. `file_size`: when not given,
    /// the file's own (fstat), or unknown for a pipe.
    FileBuffer(std::FILE* file, std::string_view kind, const std::string& shown,
               size_t max_line_bytes, std::optional<uint64_t> file_size = {});
    /// All of the text at once (an OBJ file converted from UTF-16).
    FileBuffer(std::string text, std::string_view kind, const std::string& shown,
               size_t max_line_bytes);

    /// The next line without its "\n" or "\r\n"; false at the end of the file. The last line
    /// may lack its "\n". The view lasts until the next call. Throws IoError for a line longer
    /// than max_line_bytes ("line N", counting the lines read) or a failed read.
    bool next_line(std::string_view& line);
    /// The number of lines next_line has returned.
    size_t lines_read() const { return m_lines; }

    // Bytes, for binary data.
    const char* pos() const { return m_pos; }
    size_t available() const { return static_cast<size_t>(m_end - m_pos); }
    /// At least n contiguous bytes at pos(); false when the file ends first.
    bool ensure(size_t n) { return available() >= n || refill(n, false); }
    void advance(size_t n) { m_pos += n; }
    /// Skips n bytes; false when the file ends first.
    bool skip(uint64_t n);
    /// The offset in the file of pos().
    uint64_t offset() const {
        return m_buffer_offset + static_cast<uint64_t>(m_pos - m_buffer.data());
    }
    /// Bytes after pos(), by the file's size (0 when it is unknown).
    uint64_t remaining() const { return m_file_size - std::min(m_file_size, offset()); }

private:
    std::FILE* m_file = nullptr;
    std::string_view m_kind;
    const std::string& m_shown;
    size_t m_max_line_bytes;
    uint64_t m_file_size = 0;
    std::vector<char> m_buffer;
    const char* m_pos = nullptr;
    const char* m_end = nullptr;
    uint64_t m_buffer_offset = 0;  ///< file offset of m_buffer[0]
    bool m_eof = false;
    size_t m_lines = 0;

    /// Reads until n bytes are available at pos() or the file ends; `line`: for next_line (the
    /// error names the line).
    bool refill(size_t n, bool line);
    [[noreturn]] void read_failed() const;
};

}  // namespace illum::io
