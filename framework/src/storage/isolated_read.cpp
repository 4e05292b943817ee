#include "isolated_read.h"

#include <fmt/format.h>
#include <poll.h>
#include <signal.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>

namespace pdeode::storage_detail {

namespace {

bool WriteAll(int fd, const char* data, std::size_t size) {
  while (size > 0) {
    const ssize_t written = ::write(fd, data, size);
    if (written < 0 && errno == EINTR) continue;
    if (written <= 0) return false;
    data += written;
    size -= static_cast<std::size_t>(written);
  }
  return true;
}

}  // namespace

IsolatedResult RunIsolated(const std::function<std::string()>& work, std::chrono::seconds timeout) {
  IsolatedResult result;
  int fds[2];
  if (::pipe(fds) != 0) {
    result.payload = work();
    result.ok = true;
    return result;
  }
  const pid_t child = ::fork();
  if (child < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    result.payload = work();
    result.ok = true;
    return result;
  }
  if (child == 0) {
    ::close(fds[0]);
    int status = 1;
    try {
      const std::string payload = work();
      status = WriteAll(fds[1], payload.data(), payload.size()) ? 0 : 1;
    } catch (...) {
      status = 1;
    }
    ::_exit(status);  // no atexit handlers, no flush of the parent's buffers
  }
  ::close(fds[1]);
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  bool timed_out = false;
  char buffer[65536];
  while (true) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      timed_out = true;
      break;
    }
    pollfd wait{fds[0], POLLIN, 0};
    const int ready = ::poll(&wait, 1, static_cast<int>(left.count()));
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0) {
      timed_out = ready == 0;
      break;
    }
    const ssize_t got = ::read(fds[0], buffer, sizeof buffer);
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) break;  // end of the child's output
    result.payload.append(buffer, static_cast<std::size_t>(got));
  }
  ::close(fds[0]);
  if (timed_out) ::kill(child, SIGKILL);
  int status = 0;
  while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
  }
  if (timed_out) {
    result.failure = fmt::format("reading it did not finish within {} s (a damaged file that makes libhdf5 loop)",
                                 timeout.count());
  } else if (WIFSIGNALED(status)) {
    result.failure = fmt::format("reading it crashed libhdf5 (signal {}, {}): the file is damaged", WTERMSIG(status),
                                 ::strsignal(WTERMSIG(status)));
  } else if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    result.failure = "reading it failed in the reading process";
  } else {
    result.ok = true;
  }
  if (!result.ok) result.payload.clear();
  return result;
}

void PutString(std::string* out, const std::string& value) {
  const std::uint64_t size = value.size();
  out->append(reinterpret_cast<const char*>(&size), sizeof size);
  out->append(value);
}

void PutNumber(std::string* out, double value) { out->append(reinterpret_cast<const char*>(&value), sizeof value); }

bool GetString(const std::string& in, std::size_t* at, std::string* value) {
  std::uint64_t size = 0;
  if (in.size() - *at < sizeof size) return false;
  std::memcpy(&size, in.data() + *at, sizeof size);
  *at += sizeof size;
  if (in.size() - *at < size) return false;
  value->assign(in, *at, static_cast<std::size_t>(size));
  *at += static_cast<std::size_t>(size);
  return true;
}

bool GetNumber(const std::string& in, std::size_t* at, double* value) {
  if (in.size() - *at < sizeof *value) return false;
  std::memcpy(value, in.data() + *at, sizeof *value);
  *at += sizeof *value;
  return true;
}

}  // namespace pdeode::storage_detail
