#include "tools/batch_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>
#include <utility>

#include "tools/commands.h"

namespace kine::cli {

namespace {

// -1 (with errno EROFS or EACCES) when the file is not there and cannot be made.
int openLockFile(const std::string& path, bool absent_ok) {
  int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW | O_NOCTTY, 0644);
  // A lock file someone else made, or a folder we may only read: a read-only descriptor
  // takes the same locks (only the pid text is not written then).
  if (fd < 0 && (errno == EACCES || errno == EROFS)) {
    const int denied = errno;
    fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW | O_NOCTTY);
    if (fd < 0 && errno == ENOENT) errno = denied;
    if (fd < 0 && absent_ok && (errno == EACCES || errno == EROFS)) return -1;
  }
  if (fd < 0) throw OutputError("cannot open the lock file " + path + ": " + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    throw OutputError("cannot use the lock file " + path + ": it is not a regular file");
  }
  return fd;
}

void writePid(int fd) {
  const std::string text = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd, 0) == 0) {
    [[maybe_unused]] const ssize_t n = ::pwrite(fd, text.data(), text.size(), 0);  // for messages only
  }
}

int flockMode(BatchLock::Mode mode) { return mode == BatchLock::Mode::kShared ? LOCK_SH : LOCK_EX; }

// The pids /proc/locks gives for flock locks on the file (Linux; empty where it cannot tell,
// as on some network file systems).
std::set<long> procLockHolders(const std::string& path) {
  std::set<long> pids;
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return pids;
  char device[64];
  std::snprintf(device, sizeof device, "%02x:%02x:%llu", major(st.st_dev), minor(st.st_dev), static_cast<unsigned long long>(st.st_ino));
  std::ifstream in("/proc/locks");
  for (std::string line; std::getline(in, line);) {
    std::istringstream fields(line);
    std::string id, kind, advisory, access, inode;
    long pid = 0;
    if (!(fields >> id >> kind) || kind == "->" || kind != "FLOCK") continue;  // "->": a waiter, not a holder
    if (!(fields >> advisory >> access >> pid >> inode)) continue;
    if (inode == device && pid > 0 && pid != ::getpid()) pids.insert(pid);
  }
  return pids;
}

}  // namespace

BatchLock::BatchLock(BatchLock&& other) noexcept : fd_(std::exchange(other.fd_, -1)) {}

BatchLock& BatchLock::operator=(BatchLock&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = std::exchange(other.fd_, -1);
  }
  return *this;
}

BatchLock::~BatchLock() {
  if (fd_ >= 0) ::close(fd_);  // closing the last descriptor lets go of the flock
}

std::string lockHolder(const std::string& path) {
  const std::set<long> pids = procLockHolders(path);
  if (!pids.empty()) {
    std::string s = pids.size() == 1 ? "pid " : "pids ";
    for (auto it = pids.begin(); it != pids.end(); ++it) s += (it == pids.begin() ? "" : ", ") + std::to_string(*it);
    return s;
  }
  std::ifstream in(path);
  long pid = 0;
  if (in >> pid && pid > 0) return "pid " + std::to_string(pid);
  return "another process";
}

BatchLock BatchLock::take(const std::string& path, Mode mode, const std::string& busy, bool read_only_ok) {
  const int fd = openLockFile(path, read_only_ok);
  if (fd < 0) return BatchLock();  // a folder no one here may write to: nothing to keep apart from
  while (::flock(fd, flockMode(mode) | LOCK_NB) != 0) {
    if (errno == EINTR) continue;
    const int error = errno;
    ::close(fd);
    if (error == EWOULDBLOCK) throw BatchBusyError(path + ": held by " + lockHolder(path) + ": " + busy);
    throw OutputError("cannot lock " + path + ": " + std::strerror(error));
  }
  writePid(fd);
  return BatchLock(fd);
}

BatchLock BatchLock::wait(const std::string& path, Mode mode, const std::function<void(const std::string& holder)>& waiting) {
  const int fd = openLockFile(path, false);
  if (::flock(fd, flockMode(mode) | LOCK_NB) != 0) {
    if (errno != EWOULDBLOCK && errno != EINTR) {
      const int error = errno;
      ::close(fd);
      throw OutputError("cannot lock " + path + ": " + std::strerror(error));
    }
    if (waiting) waiting(lockHolder(path));
    while (::flock(fd, flockMode(mode)) != 0) {
      if (errno == EINTR) continue;
      const int error = errno;
      ::close(fd);
      throw OutputError("cannot lock " + path + ": " + std::strerror(error));
    }
  }
  writePid(fd);
  return BatchLock(fd);
}

std::string batchLockPath(const std::string& dir) { return dir + "/batch.lock"; }
std::string jobLockPath(const std::string& job_folder) { return job_folder + "/job.lock"; }

}  // namespace kine::cli
