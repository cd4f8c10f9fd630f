// Row-by-row output with an atomic final rename.
#include "sheetflow/io/growing_file.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace sheetflow {

GrowingFile::GrowingFile(std::string path, const std::string& header)
    : path_(std::move(path)), partial_(path_ + ".partial") {
  file_ = std::fopen(partial_.c_str(), "w");
  if (!file_) throw std::runtime_error("cannot write " + partial_ + ": " + std::strerror(errno));
  append(header + "\n");
  flush();
}

GrowingFile::~GrowingFile() {
  if (file_) std::fclose(file_);
}

void GrowingFile::append(const std::string& text) {
  if (!file_) throw std::logic_error(path_ + " is finished; nothing more can be appended");
  if (std::fwrite(text.data(), 1, text.size(), file_) != text.size())
    throw std::runtime_error("cannot write " + partial_ + ": " + std::strerror(errno));
}

void GrowingFile::flush() {
  if (file_ && std::fflush(file_) != 0) throw std::runtime_error("cannot write " + partial_ + ": " + std::strerror(errno));
}

void GrowingFile::finish() {
  if (!file_) return;
  flush();
  const bool synced = ::fsync(::fileno(file_)) == 0;
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  if (!synced || !closed) throw std::runtime_error("cannot flush " + partial_ + ": " + std::strerror(errno));
  if (std::rename(partial_.c_str(), path_.c_str()) != 0)
    throw std::runtime_error("cannot rename " + partial_ + " to " + path_ + ": " + std::strerror(errno));
}

}  // namespace sheetflow
