// Atomic file writes, for every file illum writes (images, scene files, render states): the
// bytes go to a temporary file in the same folder, which is fsynced and renamed over the
// target, so a failure or a kill never leaves a half-written or clobbered file. A symbolic link
// is written through (its target is replaced, the link stays); a FIFO or device (/dev/null,
// /dev/stdout) is written straight into.
#pragma once

#include <filesystem>
#include <span>
#include <vector>

namespace illum::io {

/// Writes `bytes` to a fresh temporary file beside `path` (beside the last link's target when
/// `path` is a symbolic link), fsyncs it, renames it over and fsyncs the folder (what
/// write_image does after encoding); into a FIFO, device or socket, and through /proc or
/// /dev/fd links, writes straight (appending). Throws IoError naming the path and the reason.
void write_file_atomically(const std::filesystem::path& path,
                           const std::vector<unsigned char>& bytes);
/// The same for bytes in several parts (written in order, without copying them together).
void write_file_atomically(const std::filesystem::path& path,
                           std::span<const std::span<const unsigned char>> parts);

/// True when write_file_atomically writes `path` straight, not by replacing a file: an
/// existing FIFO, device or socket (after links), or a path through /proc or /dev/fd.
bool writes_straight(const std::filesystem::path& path);

}  // namespace illum::io
