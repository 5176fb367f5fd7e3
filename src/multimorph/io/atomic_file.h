#pragma once
//! Atomic file writing: a writer never leaves a half-written file where the target was.
#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>

#include "multimorph/io/byte_sink.h"

namespace mm {

//! A file written under a temporary name in the target's directory and renamed over the target
//! by commit() (rename(2) is atomic within one file system). Destroyed without commit() (an
//! exception, an early return) it removes the temporary file and leaves the target untouched.
//! A symbolic link as target is followed: the file it points to is replaced.
class AtomicFile final : public ByteSink {
 public:
  using ByteSink::write;
  //! \throw IoError "<target>: <why>" when the temporary file cannot be created.
  explicit AtomicFile(const std::filesystem::path& target);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  //! Appends bytes (buffered). \throw IoError (disk full, ...).
  void write(std::string_view bytes) override;
  //! Flushes, closes and renames over the target. \throw IoError; the target is then untouched.
  void commit();

  [[nodiscard]] const std::filesystem::path& target() const { return target_; }
  [[nodiscard]] const std::filesystem::path& temporary() const { return temporary_; }

 private:
  void flush();
  void write_all(const char* data, std::size_t size);
  [[noreturn]] void fail(const std::string& what);

  std::filesystem::path target_;
  std::filesystem::path temporary_;
  int fd_ = -1;
  std::string buffer_;
};

//! Writes `bytes` to `target` through an AtomicFile. \throw IoError.
void write_file_atomically(const std::filesystem::path& target, std::string_view bytes);

}  // namespace mm
