// Locks that keep the commands sharing one batch folder apart: flock(2) on a lock file whose
// text is the pid of the process that last took it. The kernel's lock is what counts, and it
// goes with its holder, so a killed run leaves no stale lock (its pid text alone locks nothing).
// DIR/batch.lock: a whole-folder `batch run`, `merge` and `plan` hold it alone; `run --shard`
// and `run --index` (Slurm's array tasks, which run side by side) share it, and each job they
// run is guarded by the job folder's job.lock as well.
#pragma once

#include <functional>
#include <stdexcept>
#include <string>

namespace kine::cli {

// The folder is in use by another process: the command did nothing (exit status 1).
class BatchBusyError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class BatchLock {
 public:
  enum class Mode { kShared, kExclusive };

  BatchLock() = default;  // holds nothing
  BatchLock(BatchLock&& other) noexcept;
  BatchLock& operator=(BatchLock&& other) noexcept;
  BatchLock(const BatchLock&) = delete;
  BatchLock& operator=(const BatchLock&) = delete;
  ~BatchLock();  // lets go

  // Takes the lock on `path` (made if missing) without waiting. When another process holds it,
  // throws BatchBusyError "PATH: held by pid N: <busy>". Throws OutputError when the lock file
  // cannot be made or opened; with `read_only_ok`, a lock file that is not there and cannot be
  // made (a read-only folder: no run can write there either) gives a lock that holds nothing.
  static BatchLock take(const std::string& path, Mode mode, const std::string& busy, bool read_only_ok = false);
  // Takes it, waiting as long as another process holds it; `waiting` is called once, with the
  // holder ("pid N"), before the wait.
  static BatchLock wait(const std::string& path, Mode mode, const std::function<void(const std::string& holder)>& waiting);

  bool held() const { return fd_ >= 0; }

 private:
  explicit BatchLock(int fd) : fd_(fd) {}
  int fd_ = -1;
};

// DIR/batch.lock, and the lock of one job's folder.
std::string batchLockPath(const std::string& dir);
std::string jobLockPath(const std::string& job_folder);

// Who holds the lock on `path` now, as "pid N" (or "pids N, M" for shared holders), for a
// message; "another process" when that cannot be told.
std::string lockHolder(const std::string& path);

}  // namespace kine::cli
