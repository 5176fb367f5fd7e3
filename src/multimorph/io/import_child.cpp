// Imports in a child process: Assimp has crashes, runaway allocations and endless loops on
// hostile files, and a library's caller cannot catch any of them. The child (fork, no exec: a
// library has no executable of its own) runs the import, writes the mesh through a pipe and
// _exits; the parent reads while it waits, so that a large mesh never blocks on a full pipe, and
// turns a signal, a memory overrun or a timeout into one line.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <new>
#include <optional>

#include "multimorph/io/detail/readers.h"

// Sanitizer runtimes reserve terabytes of address space, so RLIMIT_AS cannot bound them; there
// the parent's polling of the child's resident memory is the bound.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define MM_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || __has_feature(memory_sanitizer)
#define MM_SANITIZED 1
#endif
#endif

namespace mm::detail {
namespace {

using Clock = std::chrono::steady_clock;

constexpr std::uint32_t kMagic = 0x4149'4d4d;  // "MMIA" little-endian: the answer's first and last word
constexpr std::uint8_t kMesh = 0, kError = 1;
constexpr int kOutOfMemoryStatus = 97;  // the child's exit status when an allocation failed
constexpr int kOrphanStatus = 98;       // the parent was gone before the child started
// How often the parent looks at the child's memory while no data arrives.
constexpr auto kPollInterval = std::chrono::milliseconds(10);

// ---------------------------------------------------------------- memory of a process

// Virtual and resident bytes from /proc/<pid>/statm (pid 0: this process); {0, 0} when unreadable
// (the child ended).
struct Memory {
  std::uint64_t virtual_bytes = 0, resident_bytes = 0;
};
Memory memory_of(pid_t pid) {
  char path[64];
  if (pid == 0) {
    std::snprintf(path, sizeof path, "/proc/self/statm");
  } else {
    std::snprintf(path, sizeof path, "/proc/%d/statm", static_cast<int>(pid));
  }
  const int fd = ::open(path, O_RDONLY | O_CLOEXEC);
  if (fd < 0) return {};
  char text[256];
  const ssize_t n = ::read(fd, text, sizeof text - 1);
  ::close(fd);
  if (n <= 0) return {};
  text[n] = '\0';
  unsigned long long pages = 0, resident = 0;
  if (std::sscanf(text, "%llu %llu", &pages, &resident) != 2) return {};
  const auto page = static_cast<std::uint64_t>(::sysconf(_SC_PAGESIZE));
  return {pages * page, resident * page};
}

// ---------------------------------------------------------------- the child

bool write_all(int fd, const void* data, std::size_t size) {
  const char* p = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t n = ::write(fd, p, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    p += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}
template <class T>
bool write_value(int fd, const T& value) {
  return write_all(fd, &value, sizeof value);
}
bool write_string(int fd, const std::string& s) {
  return write_value(fd, static_cast<std::uint64_t>(s.size())) && write_all(fd, s.data(), s.size());
}

// The answer: magic, kind, then the error message or the info and the mesh, then magic again.
// The mesh is written straight from its arrays (no copy of it is made).
bool write_mesh(int fd, const TriMesh& mesh, const ReadInfo& info) {
  bool ok = write_value(fd, kMagic) && write_value(fd, kMesh) && write_string(fd, info.format) &&
            write_string(fd, info.encoding) && write_value(fd, static_cast<std::int32_t>(info.meshes_merged)) &&
            write_value(fd, static_cast<std::int32_t>(info.welded_vertices)) &&
            write_value(fd, static_cast<std::uint64_t>(info.notes.size()));
  for (const std::string& note : info.notes) ok = ok && write_string(fd, note);
  static_assert(sizeof(Vec3) == 3 * sizeof(double) && sizeof(Tri) == 3 * sizeof(int));
  return ok && write_value(fd, static_cast<std::uint64_t>(mesh.positions.size())) &&
         write_all(fd, mesh.positions.data(), mesh.positions.size() * sizeof(Vec3)) &&
         write_value(fd, static_cast<std::uint64_t>(mesh.triangles.size())) &&
         write_all(fd, mesh.triangles.data(), mesh.triangles.size() * sizeof(Tri)) && write_value(fd, kMagic);
}
bool write_error(int fd, const char* message) {
  const std::string text = message;
  return write_value(fd, kMagic) && write_value(fd, kError) && write_string(fd, text) && write_value(fd, kMagic);
}

[[noreturn]] void run_child(int fd, pid_t parent, const std::function<TriMesh(ReadInfo&)>& import,
                            std::uint64_t address_space_limit) {
  // Die with the parent; the parent may already be gone.
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != parent) ::_exit(kOrphanStatus);
  // Only the pipe stays open (and stdin/out/err): the parent's sockets and the pipes of imports
  // other threads run are not the child's to hold.
  const auto close_from_to = [](unsigned first, unsigned last) {
    if (first > last) return;
    if (::close_range(first, last, 0) == 0) return;
    const long open_max = ::sysconf(_SC_OPEN_MAX);
    for (long d = first; d <= std::min<long>(last, open_max > 0 ? open_max : 1024); ++d) ::close(static_cast<int>(d));
  };
  close_from_to(3, static_cast<unsigned>(fd) - 1);
  close_from_to(static_cast<unsigned>(fd) + 1, ~0U);
  // A crash ends the child with its signal (not a handler the parent installed), without a core
  // file; the parent's blocked signals and its SIGPIPE handling do not apply here.
  for (const int s : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT, SIGTRAP, SIGSYS, SIGINT, SIGTERM, SIGHUP, SIGQUIT}) {
    ::signal(s, SIG_DFL);
  }
  ::signal(SIGPIPE, SIG_IGN);
  sigset_t none;
  sigemptyset(&none);
  ::sigprocmask(SIG_SETMASK, &none, nullptr);
  const struct rlimit no_core = {0, 0};
  ::setrlimit(RLIMIT_CORE, &no_core);
  if (address_space_limit > 0) {
    struct rlimit as {};
    ::getrlimit(RLIMIT_AS, &as);
    as.rlim_cur = std::min<rlim_t>(as.rlim_max, static_cast<rlim_t>(address_space_limit));
    ::setrlimit(RLIMIT_AS, &as);
  }
  // A failed allocation ends the child at once with a status the parent knows (Assimp would
  // otherwise catch std::bad_alloc and report it as a parse error).
  std::set_new_handler([] { ::_exit(kOutOfMemoryStatus); });
  bool written = false;
  try {
    ReadInfo info;
    const TriMesh mesh = import(info);
    written = write_mesh(fd, mesh, info);
  } catch (const std::bad_alloc&) {
    ::_exit(kOutOfMemoryStatus);
  } catch (const std::exception& e) {
    written = write_error(fd, e.what());
  } catch (...) {
    written = write_error(fd, "the importer failed with an unknown exception");
  }
  // _exit: no exit handlers, no static destructors, no stdio flush of the parent's buffers.
  ::_exit(written ? 0 : 1);
}

// ---------------------------------------------------------------- the parent

// Reads the child's answer in order; every call is false when the data does not hold what it reads.
class AnswerReader {
 public:
  explicit AnswerReader(std::string_view data) : data_(data) {}

  template <class T>
  bool value(T& out) {
    if (data_.size() - pos_ < sizeof(T)) return false;
    std::memcpy(&out, data_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return true;
  }
  bool string(std::string& out) {
    std::uint64_t n = 0;
    if (!value(n) || n > data_.size() - pos_) return false;
    out.assign(data_.data() + pos_, n);
    pos_ += n;
    return true;
  }
  // A count, then that many elements into `out`: the count is checked against what is left first.
  template <class T>
  bool array(std::vector<T>& out) {
    std::uint64_t n = 0;
    if (!value(n) || n > (data_.size() - pos_) / sizeof(T)) return false;
    out.resize(n);
    if (n > 0) std::memcpy(static_cast<void*>(out.data()), data_.data() + pos_, n * sizeof(T));
    pos_ += n * sizeof(T);
    return true;
  }
  [[nodiscard]] bool at_end() const { return pos_ == data_.size(); }

 private:
  std::string_view data_;
  std::size_t pos_ = 0;
};

std::string one_line(std::string s) {
  std::replace_if(
      s.begin(), s.end(), [](char c) { return c == '\n' || c == '\r'; }, ' ');
  return s;
}

// The mesh, or the importer's error message thrown as FormatError.
TriMesh parse_answer(std::string_view data, ReadInfo& info) {
  const auto malformed = [] { fail("the importer's answer was malformed"); };
  AnswerReader in(data);
  std::uint32_t magic = 0;
  std::uint8_t kind = 0;
  if (!in.value(magic) || magic != kMagic || !in.value(kind)) malformed();
  if (kind == kError) {
    std::string message;
    if (!in.string(message) || !in.value(magic) || magic != kMagic || !in.at_end()) malformed();
    fail(one_line(message.empty() ? "the importer failed" : message));
  }
  if (kind != kMesh) malformed();
  ReadInfo got;
  std::int32_t merged = 0, welded = 0;
  std::uint64_t notes = 0;
  if (!in.string(got.format) || !in.string(got.encoding) || !in.value(merged) || !in.value(welded) ||
      !in.value(notes) || notes > data.size()) {
    malformed();
  }
  got.meshes_merged = merged;
  got.welded_vertices = welded;
  for (std::uint64_t i = 0; i < notes; ++i) {
    if (!in.string(got.notes.emplace_back())) malformed();
  }
  TriMesh mesh;
  if (!in.array(mesh.positions) || !in.array(mesh.triangles) || !in.value(magic) || magic != kMagic || !in.at_end()) {
    malformed();
  }
  // The parent's own check: the readers promise every index in range.
  const auto nv = static_cast<std::uint32_t>(mesh.positions.size());
  for (const Tri& t : mesh.triangles) {
    for (const int v : t) {
      if (static_cast<std::uint32_t>(v) >= nv) malformed();
    }
  }
  info = std::move(got);
  return mesh;
}

// "SIGSEGV" for 11 (glibc's abbreviations).
std::string signal_name(int s) {
  const char* abbreviation = ::sigabbrev_np(s);
  return abbreviation != nullptr ? std::string("SIG") + abbreviation : "an unknown signal";
}

std::string format_number(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", x);
  return text;
}

// The child until it is reaped: killed and reaped on every way out of the parent's wait.
struct Child {
  pid_t pid = -1;
  ~Child() {
    if (pid > 0) {
      ::kill(pid, SIGKILL);
      reap();
    }
  }
  // The wait status; -1 when there is none (SIGCHLD ignored: the kernel reaped it).
  int reap() {
    int status = 0;
    pid_t r;
    do {
      r = ::waitpid(pid, &status, 0);
    } while (r < 0 && errno == EINTR);
    pid = -1;
    return r < 0 ? -1 : status;
  }
};

struct Fd {
  int fd = -1;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

TriMesh import_in_child(const std::function<TriMesh(ReadInfo&)>& import, const ImporterBudget& budget, ReadInfo& info) {
  const std::uint64_t memory = std::min(budget.memory_bytes, std::uint64_t{1} << 50);  // sums below cannot wrap
  const std::string too_much_memory =
      "the importer needed more than " + format_number(static_cast<double>(memory) / 1e9) + " GB";
  const std::string too_slow = "the importer took more than " + format_number(budget.seconds) + " s";
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) fail(std::string("cannot start the importer: ") + std::strerror(errno));
  Fd read_end{fds[0]}, write_end{fds[1]};
  // The child inherits the parent's mappings: its budget counts from there.
  const Memory inherited = memory_of(0);
#ifdef MM_SANITIZED
  const std::uint64_t address_space_limit = 0;
#else
  // 0 (no limit) when the parent's size is unknown; the polling below still bounds the child.
  const std::uint64_t address_space_limit = inherited.virtual_bytes == 0 ? 0 : inherited.virtual_bytes + memory;
#endif
  const pid_t parent = ::getpid();
  Child child;
  child.pid = ::fork();
  if (child.pid < 0) fail(std::string("cannot start the importer: ") + std::strerror(errno));
  if (child.pid == 0) {
    ::close(fds[0]);
    run_child(fds[1], parent, import, address_space_limit);
  }
  ::close(write_end.fd);
  write_end.fd = -1;
  ::fcntl(read_end.fd, F_SETFL, ::fcntl(read_end.fd, F_GETFL) | O_NONBLOCK);

  // Read while the child runs, watching the clock and the memory, until it has ended and the
  // pipe is drained. The end is the child's exit, not EOF: a child forked meanwhile by another
  // thread may hold a copy of the write end. The answer can be no larger than the memory the
  // child was allowed (plus a little framing).
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(std::max(budget.seconds, 0.0)));
  const std::uint64_t max_answer = memory + (std::uint64_t{1} << 20);
  std::string answer;
  bool eof = false;
  // Reads what the pipe holds now; false when the answer is too large.
  const auto drain = [&] {
    for (;;) {
      char chunk[1 << 16];
      const ssize_t n = ::read(read_end.fd, chunk, sizeof chunk);
      if (n > 0) {
        answer.append(chunk, static_cast<std::size_t>(n));
        if (answer.size() > max_answer) return false;
        continue;
      }
      if (n < 0 && errno == EINTR) continue;
      if (n < 0 && errno != EAGAIN) fail(std::string("reading from the importer: ") + std::strerror(errno));
      eof |= n == 0;
      return true;
    }
  };
  const auto stop = [&](const std::string& problem) {
    ::kill(child.pid, SIGKILL);
    child.reap();
    fail(problem);
  };
  std::optional<int> status;  // the wait status; nullopt after ECHILD (SIGCHLD ignored)
  auto next_memory_check = Clock::now();
  for (bool ended = false; !ended;) {
    const auto now = Clock::now();
    if (now >= deadline) stop(too_slow);
    if (now >= next_memory_check) {
      if (memory_of(child.pid).resident_bytes > inherited.resident_bytes + memory) stop(too_much_memory);
      next_memory_check = now + kPollInterval;
    }
    if (!eof) {
      const auto wait = std::min<Clock::duration>(deadline - now, kPollInterval);
      struct pollfd p = {read_end.fd, POLLIN, 0};
      const int ready = ::poll(&p, 1, static_cast<int>(std::chrono::ceil<std::chrono::milliseconds>(wait).count()));
      if (ready < 0 && errno != EINTR) fail(std::string("waiting for the importer: ") + std::strerror(errno));
      if (ready > 0 && !drain()) stop("the importer's answer was malformed");
    } else {
      ::usleep(500);  // EOF seen: the child is exiting
    }
    int s = 0;
    const pid_t r = ::waitpid(child.pid, &s, WNOHANG);
    if (r == child.pid || (r < 0 && errno == ECHILD)) {
      if (r > 0) status = s;
      child.pid = -1;
      ended = true;
    } else if (r < 0 && errno != EINTR) {
      fail(std::string("waiting for the importer: ") + std::strerror(errno));
    }
  }
  // Everything the child wrote is in the pipe or read already.
  if (!eof && !drain()) fail("the importer's answer was malformed");
  if (status) {
    if (WIFSIGNALED(*status)) {
      const int s = WTERMSIG(*status);
      const bool stopped = s == SIGINT || s == SIGTERM || s == SIGHUP || s == SIGQUIT;
      fail(std::string(stopped ? "the importer was stopped" : "the importer crashed on it") + " (signal " +
           std::to_string(s) + ": " + signal_name(s) + ")");
    }
    if (WIFEXITED(*status) && WEXITSTATUS(*status) == kOutOfMemoryStatus) fail(too_much_memory);
    if (!WIFEXITED(*status) || WEXITSTATUS(*status) != 0) {
      fail("the importer failed (exit status " + std::to_string(WEXITSTATUS(*status)) + ")");
    }
  }
  return parse_answer(answer, info);
}

}  // namespace mm::detail
