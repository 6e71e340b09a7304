// Shared by the fuzzers: a private folder for the files that the path-based readers need.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <system_error>
#include <unistd.h>

namespace illum::fuzz {

/// A folder of its own for this process (in /dev/shm when it exists: no disk writes per run),
/// removed at exit.
inline const std::filesystem::path& work_dir() {
    struct Dir {
        std::filesystem::path path;
        Dir() {
            std::filesystem::path base = std::filesystem::exists("/dev/shm")
                                             ? std::filesystem::path("/dev/shm")
                                             : std::filesystem::temp_directory_path();
            path = base / ("illum-fuzz-" + std::to_string(getpid()));
            std::filesystem::create_directories(path);
        }
        ~Dir() {
            std::error_code ec;
            std::filesystem::remove_all(path, ec);
        }
    };
    static Dir dir;
    return dir.path;
}

/// Writes `bytes` to work_dir() / name and returns the path.
inline std::filesystem::path write_file(const std::string& name, std::string_view bytes) {
    std::filesystem::path path = work_dir() / name;
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    return path;
}

inline std::string_view as_text(const uint8_t* data, size_t size) {
    return {reinterpret_cast<const char*>(data), size};
}

}  // namespace illum::fuzz
