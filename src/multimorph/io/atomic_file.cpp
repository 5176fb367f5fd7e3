#include "multimorph/io/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <random>

#include "multimorph/core/errors.h"

namespace mm {
namespace {

constexpr std::size_t kBufferSize = std::size_t{1} << 20;

std::string random_suffix() {
  static thread_local std::mt19937_64 rng{std::random_device{}()};
  constexpr char kDigits[] = "0123456789abcdefghijklmnopqrstuvwxyz";
  std::string s(8, '0');
  for (char& c : s) c = kDigits[rng() % 36];
  return s;
}

}  // namespace

AtomicFile::AtomicFile(const std::filesystem::path& target) : target_(target) {
  std::error_code ec;
  if (std::filesystem::is_symlink(target_, ec)) {
    const auto resolved = std::filesystem::weakly_canonical(target_, ec);
    if (!ec) target_ = resolved;
  }
  if (target_.filename().empty()) throw IoError(target.string() + ": not a file name");
  const std::filesystem::path dir = target_.parent_path();
  // A hidden name in the same directory: the rename stays within one file system.
  for (int attempt = 0; attempt < 16 && fd_ < 0; ++attempt) {
    std::string name = ".";  // built by appending: GCC 12 warns falsely on a + chain here
    name.append(target_.filename().string()).append(".tmp-").append(random_suffix());
    temporary_ = dir / name;
    fd_ = ::open(temporary_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd_ < 0 && errno != EEXIST) break;
  }
  if (fd_ < 0) {
    const std::string why = std::strerror(errno);
    temporary_.clear();
    throw IoError(target.string() + ": cannot create a file in " + (dir.empty() ? std::string(".") : dir.string()) +
                  ": " + why);
  }
  // Replacing a file keeps its permission bits (a new file gets 0666 less the umask).
  struct stat existing {};
  if (::stat(target_.c_str(), &existing) == 0 && S_ISREG(existing.st_mode)) {
    (void)::fchmod(fd_, existing.st_mode & 07777);
  }
  buffer_.reserve(kBufferSize);
}

AtomicFile::~AtomicFile() {
  if (fd_ >= 0) ::close(fd_);
  if (!temporary_.empty()) ::unlink(temporary_.c_str());
}

void AtomicFile::fail(const std::string& what) {
  const std::string why = std::strerror(errno);
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  if (!temporary_.empty()) ::unlink(temporary_.c_str());
  temporary_.clear();
  throw IoError(target_.string() + ": " + what + ": " + why);
}

void AtomicFile::write_all(const char* p, std::size_t size) {
  while (size > 0) {
    const ssize_t done = ::write(fd_, p, size);
    if (done < 0 && errno == EINTR) continue;
    if (done < 0) fail("write failed");
    p += done;
    size -= static_cast<std::size_t>(done);
  }
}

void AtomicFile::flush() {
  write_all(buffer_.data(), buffer_.size());
  buffer_.clear();
}

void AtomicFile::write(std::string_view bytes) {
  if (fd_ < 0) throw IoError(target_.string() + ": write after commit or failure");
  if (buffer_.size() + bytes.size() > kBufferSize) flush();
  if (bytes.size() >= kBufferSize) return write_all(bytes.data(), bytes.size());  // large blocks go straight through
  buffer_.append(bytes);
}

void AtomicFile::commit() {
  if (fd_ < 0) throw IoError(target_.string() + ": commit after commit or failure");
  flush();
  if (::close(fd_) != 0) {
    fd_ = -1;
    fail("close failed");
  }
  fd_ = -1;
  if (::rename(temporary_.c_str(), target_.c_str()) != 0) fail("cannot replace the file");
  temporary_.clear();
}

void write_file_atomically(const std::filesystem::path& target, std::string_view bytes) {
  AtomicFile file(target);
  file.write(bytes);
  file.commit();
}

}  // namespace mm
