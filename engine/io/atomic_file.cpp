#include "engine/io/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace froth {

namespace {

[[noreturn]] void throw_errno(const std::string& what, const std::string& path) {
  throw IoError(what + " '" + path + "': " + std::strerror(errno));
}

class FileDescriptor {
 public:
  FileDescriptor(const std::string& path, int flags) : fd_(::open(path.c_str(), flags)) {
    if (fd_ < 0) throw_errno("cannot open", path);
  }
  FileDescriptor(const FileDescriptor&) = delete;
  FileDescriptor& operator=(const FileDescriptor&) = delete;
  ~FileDescriptor() { ::close(fd_); }
  int fd() const { return fd_; }

 private:
  int fd_;
};

void fsync_or_throw(const std::string& path, int flags) {
  const FileDescriptor file(path, flags);
  if (::fsync(file.fd()) != 0) throw_errno("cannot fsync", path);
}

std::string directory_of(const std::string& path) {
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  return parent.empty() ? "." : parent.string();
}

}  // namespace

std::string temporary_path_for(const std::string& path) { return path + ".partial"; }

void fsync_path(const std::string& path) { fsync_or_throw(path, O_RDONLY); }

void write_file_atomically(const std::string& path, const std::function<void(const std::string&)>& write) {
  const std::string temporary = temporary_path_for(path);
  try {
    write(temporary);
    fsync_path(temporary);
    if (std::rename(temporary.c_str(), path.c_str()) != 0) throw_errno("cannot rename onto", path);
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw;
  }
  fsync_or_throw(directory_of(path), O_RDONLY | O_DIRECTORY);
}

void write_text_atomically(const std::string& path, const std::string& text) {
  write_file_atomically(path, [&text](const std::string& temporary) {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) throw IoError("cannot create '" + temporary + "': " + std::strerror(errno));
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    out.close();
    if (!out) throw IoError("cannot write '" + temporary + "': " + std::strerror(errno));
  });
}

}  // namespace froth
