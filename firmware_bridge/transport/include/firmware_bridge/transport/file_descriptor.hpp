#pragma once
// RAII ownership of a POSIX file descriptor.

#include <string>
#include <system_error>

namespace firmware_bridge::transport {

//! Owns one file descriptor and closes it on destruction. Move-only.
class FileDescriptor {
 public:
  FileDescriptor() = default;
  explicit FileDescriptor(int fd) : fd_(fd) {}
  FileDescriptor(FileDescriptor&& other) noexcept : fd_(other.release()) {}
  FileDescriptor& operator=(FileDescriptor&& other) noexcept;
  FileDescriptor(const FileDescriptor&) = delete;
  FileDescriptor& operator=(const FileDescriptor&) = delete;
  ~FileDescriptor() { reset(); }

  int get() const { return fd_; }
  bool valid() const { return fd_ >= 0; }
  explicit operator bool() const { return valid(); }
  //! Gives up ownership without closing.
  int release();
  //! Closes the current descriptor (if any) and takes `fd`.
  void reset(int fd = -1);

 private:
  int fd_ = -1;
};

//! A std::system_error for the current errno, with `what` naming the call and its object.
std::system_error errno_error(const std::string& what);

//! Sets O_NONBLOCK on `fd`; throws on failure.
void set_non_blocking(int fd);

}  // namespace firmware_bridge::transport
