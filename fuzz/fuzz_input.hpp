// Helpers shared by the fuzz targets: the input as text, a per-process scratch file for readers that take
// a path, and a way to report a broken property. Each target catches only its reader's documented error:
// any other exception escapes, std::terminate aborts, and libFuzzer keeps the input as a crash.
#pragma once

#include <stdlib.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace sheetflow::fuzz {

inline std::string text_of(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// A file in a fresh folder (one per process: libFuzzer's -jobs run side by side), removed when the process
// ends normally. In /dev/shm when there is one: rewriting a disk file thousands of times a second is ten
// times slower (ext4 flushes a file truncated and written again).
class ScratchFile {
 public:
  explicit ScratchFile(const std::string& name) {
    std::error_code ec;
    const std::filesystem::path memory = "/dev/shm";
    const auto base = std::filesystem::is_directory(memory, ec) && ::access(memory.c_str(), W_OK) == 0
                          ? memory
                          : std::filesystem::temp_directory_path();
    std::string pattern = (base / "sheetflow-fuzz-XXXXXX").string();
    std::vector<char> buffer(pattern.begin(), pattern.end());
    buffer.push_back('\0');
    if (::mkdtemp(buffer.data()) == nullptr) {
      std::perror("sheetflow fuzz: mkdtemp");
      std::abort();
    }
    folder_ = buffer.data();
    path_ = (folder_ / name).string();
  }
  ~ScratchFile() {
    std::error_code ec;
    std::filesystem::remove_all(folder_, ec);
  }
  ScratchFile(const ScratchFile&) = delete;
  ScratchFile& operator=(const ScratchFile&) = delete;

  // Replaces the file's content with `bytes` and returns its path.
  const std::string& write(const std::string& bytes) const {
    std::ofstream out(path_, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.close();
    if (!out) {
      std::fprintf(stderr, "sheetflow fuzz: cannot write %s\n", path_.c_str());
      std::abort();
    }
    return path_;
  }
  const std::string& path() const { return path_; }

 private:
  std::filesystem::path folder_;
  std::string path_;
};

// A property the input broke that is not an exception (a round trip that does not come back): reported as a
// crash, so that libFuzzer keeps the input.
[[noreturn]] inline void broken(const std::string& what) {
  std::fprintf(stderr, "sheetflow fuzz: %s\n", what.c_str());
  std::abort();
}

}  // namespace sheetflow::fuzz
