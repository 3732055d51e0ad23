#include "formats/interrupt_cleanup.h"

#include <atomic>
#include <cerrno>
#include <climits>
#include <csignal>
#include <cstring>
#include <filesystem>

#include <signal.h>
#include <unistd.h>

namespace kine::formats {

namespace {

// A fixed table the signal handler can read without allocating or locking: a slot is free
// (0), being filled (1), or holds a file (2) or a folder (3).
constexpr int kSlots = 256;
constexpr int kFree = 0, kFilling = 1, kFile = 2, kFolder = 3;
struct Slot {
  std::atomic<int> state{kFree};
  char path[PATH_MAX];
};
Slot slots[kSlots];
std::atomic<bool> interruptedNow{false};

// Async-signal-safe: unlink and rmdir only. Folders in several passes, so that a folder made
// inside another goes first whatever their order in the table.
void removeListed() {
  for (Slot& s : slots) {
    if (s.state.load(std::memory_order_acquire) == kFile) ::unlink(s.path);
  }
  for (int pass = 0; pass < 16; ++pass) {
    bool removed = false;
    for (Slot& s : slots) {
      if (s.state.load(std::memory_order_acquire) == kFolder && ::rmdir(s.path) == 0) {
        s.state.store(kFree, std::memory_order_release);
        removed = true;
      }
    }
    if (!removed) break;
  }
}

extern "C" void onInterrupt(int signal) {
  const int saved = errno;
  // Another thread may be creating a file right now: it looks at the flag once the file is
  // there (interrupted()), and a second pass catches one made during the first.
  interruptedNow.store(true);
  removeListed();
  removeListed();
  struct sigaction byDefault {};
  byDefault.sa_handler = SIG_DFL;
  sigemptyset(&byDefault.sa_mask);
  ::sigaction(signal, &byDefault, nullptr);
  errno = saved;
  ::raise(signal);  // delivered, by default, once this handler returns: the process ends by it
}

// ".NAME.kine-tmp-PID-N" or ".NAME.kine-old-PID-N": the PID, or -1 for any other name.
long temporaryOwner(const std::string& name) {
  if (name.size() < 2 || name[0] != '.') return -1;
  std::size_t at = name.rfind(".kine-tmp-");
  if (at == std::string::npos) at = name.rfind(".kine-old-");
  if (at == std::string::npos || at == 0) return -1;
  const std::string rest = name.substr(at + 10);  // "PID-N"
  const std::size_t dash = rest.find('-');
  if (dash == 0 || dash == std::string::npos || dash + 1 == rest.size()) return -1;
  if (rest.find_first_not_of("0123456789-") != std::string::npos || rest.find('-', dash + 1) != std::string::npos) return -1;
  if (dash > 9) return -1;
  return std::stol(rest.substr(0, dash));
}

}  // namespace

bool interrupted() { return interruptedNow.load(); }

bool removeOnInterrupt(const std::string& path, bool folder) {
  if (path.empty() || path.size() >= PATH_MAX) return false;
  for (Slot& s : slots) {
    int expected = kFree;
    if (!s.state.compare_exchange_strong(expected, kFilling, std::memory_order_acq_rel)) continue;
    std::memcpy(s.path, path.c_str(), path.size() + 1);
    s.state.store(folder ? kFolder : kFile, std::memory_order_release);
    return true;
  }
  return false;
}

void keepOnInterrupt(const std::string& path) {
  for (Slot& s : slots) {
    const int state = s.state.load(std::memory_order_acquire);
    if ((state == kFile || state == kFolder) && path == s.path) {
      s.state.store(kFree, std::memory_order_release);
      return;
    }
  }
}

void installInterruptCleanup() {
  struct sigaction action {};
  action.sa_handler = onInterrupt;
  sigemptyset(&action.sa_mask);
  for (const int signal : {SIGINT, SIGTERM, SIGHUP}) {
    struct sigaction old {};
    // A signal the caller ignores (nohup, a background job's SIGINT) stays ignored.
    if (::sigaction(signal, nullptr, &old) == 0 && old.sa_handler == SIG_IGN) continue;
    ::sigaction(signal, &action, nullptr);
  }
}

int removeStaleTemporaries(const std::string& folder) {
  namespace fs = std::filesystem;
  std::error_code ec;
  int removed = 0;
  for (const fs::directory_entry& e : fs::directory_iterator(folder.empty() ? "." : folder, ec)) {
    const long pid = temporaryOwner(e.path().filename().string());
    if (pid <= 0) continue;
    if (pid == static_cast<long>(::getpid())) continue;  // ours, now
    if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;  // running (or not ours to ask)
    std::error_code rm;
    if (fs::is_regular_file(fs::symlink_status(e.path(), rm)) && fs::remove(e.path(), rm)) ++removed;
  }
  return removed;
}

}  // namespace kine::formats
