#pragma once
//! Where a writer's bytes go: a file written atomically (AtomicFile) or memory (StringSink). The
//! writers encode once into a sink, so `write_*(path, ...)` and `encode_*(...)` give the same bytes.
#include <cstddef>
#include <string>
#include <string_view>

namespace mm {

class ByteSink {
 public:
  virtual ~ByteSink() = default;
  //! Appends bytes. \throw IoError where the bytes cannot go (a full disk).
  virtual void write(std::string_view bytes) = 0;
  void write(const void* data, std::size_t size) { write(std::string_view(static_cast<const char*>(data), size)); }
  //! A hint: about `size` bytes will come.
  virtual void reserve(std::size_t /*size*/) {}
};

//! Bytes collected in memory.
class StringSink final : public ByteSink {
 public:
  using ByteSink::write;
  void write(std::string_view bytes) override { bytes_.append(bytes); }
  void reserve(std::size_t size) override { bytes_.reserve(size); }
  [[nodiscard]] std::string take() && { return std::move(bytes_); }

 private:
  std::string bytes_;
};

}  // namespace mm
