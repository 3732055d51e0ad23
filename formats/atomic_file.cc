#include "formats/atomic_file.h"

#include <atomic>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <ostream>
#include <streambuf>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "formats/interrupt_cleanup.h"

namespace kine::formats {

namespace {

namespace fs = std::filesystem;

[[noreturn]] void fail(const std::string& path, const std::string& why) { throw OutputError("cannot write " + path + ": " + why); }

// Writes all of `data`, retrying short writes and interruptions; 0 or the errno.
int writeAll(int fd, const char* data, std::size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    if (n == 0) return EIO;
    data += n;
    size -= static_cast<std::size_t>(n);
  }
  return 0;
}

// An output stream buffer over a file descriptor that keeps the first write error's errno
// (std::ofstream only says that something failed).
class FdStreamBuf final : public std::streambuf {
 public:
  explicit FdStreamBuf(int fd) : fd_(fd) { setp(buffer_, buffer_ + sizeof buffer_); }
  int error() const { return error_; }
  std::uint64_t written() const { return written_; }

 protected:
  int_type overflow(int_type ch) override {
    if (!drain()) return traits_type::eof();
    if (!traits_type::eq_int_type(ch, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(ch);
      pbump(1);
    }
    return traits_type::not_eof(ch);
  }
  int sync() override { return drain() ? 0 : -1; }
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    if (n < static_cast<std::streamsize>(sizeof buffer_)) return std::streambuf::xsputn(s, n);
    if (!drain() || !put(s, static_cast<std::size_t>(n))) return 0;
    return n;
  }

 private:
  bool put(const char* data, std::size_t n) {
    if (error_ == 0) error_ = writeAll(fd_, data, n);
    if (error_ == 0) written_ += n;
    return error_ == 0;
  }
  bool drain() {
    const std::size_t n = static_cast<std::size_t>(pptr() - pbase());
    setp(buffer_, buffer_ + sizeof buffer_);
    return put(buffer_, n);
  }

  int fd_;
  int error_ = 0;
  std::uint64_t written_ = 0;
  char buffer_[1 << 16];
};

using Producer = std::function<void(std::ostream&)>;

// Runs `produce` into `fd`; 0 or the errno of the first failed write. Exceptions from
// `produce` propagate unless a write had already failed (then the errno is the cause).
// `written` gets the number of bytes that reached the file.
int produceInto(int fd, const Producer& produce, std::uint64_t* written = nullptr) {
  FdStreamBuf buf(fd);
  std::ostream out(&buf);
  try {
    produce(out);
    out.flush();
  } catch (...) {
    if (buf.error() == 0) throw;
  }
  if (written) *written = buf.written();
  if (buf.error() != 0) return buf.error();
  return out ? 0 : EIO;
}

// Data on the disk before the rename, so that a crash cannot leave an empty file in place
// of the old one. Filesystems that cannot sync (EINVAL) have nothing to wait for.
int syncAndClose(int fd) {
  int err = ::fsync(fd) == 0 || errno == EINVAL || errno == EROFS ? 0 : errno;
  if (::close(fd) != 0 && err == 0) err = errno;
  return err;
}

std::atomic<unsigned> tempCounter{0};

// A new, unused name beside `target`: ".NAME.kine-tmp-PID-N" (hidden, and the same folder
// so that the rename stays on one filesystem).
std::string siblingName(const std::string& target, const char* kind) {
  const fs::path p(target);
  const std::string name = "." + p.filename().string() + "." + kind + "-" + std::to_string(::getpid()) + "-" +
                           std::to_string(tempCounter.fetch_add(1));
  return (p.parent_path() / name).string();
}

struct Temp {
  std::string path;
  int fd = -1;
};

// Opens a new temporary beside `target` with the target's permissions if it exists, else
// the usual 0666 less the umask.
Temp createTemp(const std::string& shown, const std::string& target) {
  for (int attempt = 0; attempt < 100; ++attempt) {
    Temp t{siblingName(target, "kine-tmp"), -1};
    removeOnInterrupt(t.path);  // listed before it exists: a Ctrl-C from here on removes it
    t.fd = ::open(t.path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (t.fd < 0) {
      const int err = errno;
      keepOnInterrupt(t.path);
      if (err == EEXIST) continue;
      fail(shown, std::strerror(err));
    }
    if (interrupted()) {  // made while a Ctrl-C is being handled: the process is ending
      ::close(t.fd);
      ::unlink(t.path.c_str());
      keepOnInterrupt(t.path);
      fail(shown, "interrupted");
    }
    struct stat st {};
    if (::stat(target.c_str(), &st) == 0 && S_ISREG(st.st_mode)) (void)::fchmod(t.fd, st.st_mode & 07777);
    return t;
  }
  fail(shown, "no unused temporary file name beside it");
}

bool isSpecial(const std::string& target) {
  struct stat st {};
  return ::stat(target.c_str(), &st) == 0 && !S_ISREG(st.st_mode) && !S_ISDIR(st.st_mode);
}

// A device or FIFO: written through, never replaced.
void writeThrough(const std::string& shown, const std::string& target, const Producer& produce) {
  const int fd = ::open(target.c_str(), O_WRONLY | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) fail(shown, std::strerror(errno));
  int err = 0;
  try {
    err = produceInto(fd, produce);
  } catch (...) {
    ::close(fd);
    throw;
  }
  if (::close(fd) != 0 && err == 0) err = errno;
  if (err != 0) fail(shown, std::strerror(err));
}

// Writes a complete temporary for `target` and returns its name (not yet renamed).
std::string writeTemp(const std::string& shown, const std::string& target, const Producer& produce) {
  const Temp t = createTemp(shown, target);
  int err = 0;
  std::uint64_t written = 0;
  try {
    err = produceInto(t.fd, produce, &written);
  } catch (...) {
    ::close(t.fd);
    ::unlink(t.path.c_str());
    keepOnInterrupt(t.path);
    throw;
  }
  // The file must hold every byte produced: checked on the file itself before it replaces
  // the target, so a file that is there is complete.
  struct stat st {};
  const bool sized = err != 0 || (::fstat(t.fd, &st) == 0 && static_cast<std::uint64_t>(st.st_size) == written);
  const int closeErr = syncAndClose(t.fd);
  if (err == 0) err = closeErr;
  if (err != 0 || !sized) {
    ::unlink(t.path.c_str());
    keepOnInterrupt(t.path);
    if (!sized) {
      fail(shown, "the file holds " + std::to_string(st.st_size) + " bytes where " + std::to_string(written) + " were written");
    }
    fail(shown, std::strerror(err));
  }
  return t.path;
}

void writeOne(const std::string& path, const Producer& produce) {
  const std::string target = resolveOutputPath(path);
  if (isSpecial(target)) return writeThrough(path, target, produce);
  const std::string temp = writeTemp(path, target, produce);
  if (::rename(temp.c_str(), target.c_str()) != 0) {
    const int err = errno;
    ::unlink(temp.c_str());
    keepOnInterrupt(temp);
    fail(path, std::strerror(err));
  }
  keepOnInterrupt(temp);
}

}  // namespace

std::string resolveOutputPath(const std::string& path) {
  fs::path p(path);
  for (int links = 0;; ++links) {
    std::error_code ec;
    if (!fs::is_symlink(fs::symlink_status(p, ec))) return p.string();
    if (links == 40) fail(path, std::strerror(ELOOP));
    const fs::path to = fs::read_symlink(p, ec);
    if (ec) fail(path, ec.message());
    p = to.is_absolute() ? to : p.parent_path() / to;
  }
}

bool isSpecialFile(const std::string& path) { return isSpecial(path); }

void writeFileAtomically(const std::string& path, const std::string& contents) {
  writeOne(path, [&](std::ostream& out) { out.write(contents.data(), static_cast<std::streamsize>(contents.size())); });
}

void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write) { writeOne(path, write); }

void writeFilesAtomically(const std::vector<FileContents>& files) {
  std::vector<std::string> targets;
  for (const FileContents& f : files) {
    targets.push_back(resolveOutputPath(f.path));
    if (isSpecial(targets.back())) fail(f.path, "not a regular file (files written together must be renamed together)");
  }
  std::vector<std::string> temps;
  auto removeAll = [](const std::vector<std::string>& names) {
    for (const std::string& n : names)
      if (!n.empty()) ::unlink(n.c_str());
  };
  // Every temporary and backup name off the interrupt list when this returns or throws: by
  // then each is renamed into place or removed.
  std::vector<std::string> listed;
  struct Unlist {
    std::vector<std::string>& names;
    ~Unlist() {
      for (const std::string& n : names) keepOnInterrupt(n);
    }
  } unlist{listed};
  try {
    for (std::size_t k = 0; k < files.size(); ++k) {
      const std::string& contents = files[k].contents;
      temps.push_back(writeTemp(files[k].path, targets[k], [&](std::ostream& out) {
        out.write(contents.data(), static_cast<std::streamsize>(contents.size()));
      }));
      listed.push_back(temps.back());
    }
  } catch (...) {
    removeAll(temps);
    throw;
  }
  // A second name for every old file (a hard link, nothing copied), so that a rename
  // failing midway can put back the files already replaced. Where a link is not possible
  // (a filesystem without them), that target's new file stays: never delete an old file.
  std::vector<std::string> backups(files.size());
  std::vector<bool> existed(files.size(), false);
  for (std::size_t k = 0; k < files.size(); ++k) {
    struct stat st {};
    if (::lstat(targets[k].c_str(), &st) != 0) continue;
    existed[k] = true;
    if (!S_ISREG(st.st_mode)) continue;
    for (int attempt = 0; attempt < 100; ++attempt) {
      const std::string name = siblingName(targets[k], "kine-old");
      removeOnInterrupt(name);  // a second name only: the old file keeps its own
      if (::link(targets[k].c_str(), name.c_str()) == 0) {
        backups[k] = name;
        listed.push_back(name);
        break;
      }
      const int err = errno;
      keepOnInterrupt(name);
      if (err != EEXIST) break;
    }
  }
  for (std::size_t k = 0; k < files.size(); ++k) {
    if (::rename(temps[k].c_str(), targets[k].c_str()) == 0) continue;
    const int err = errno;
    for (std::size_t done = 0; done < k; ++done) {
      if (!backups[done].empty()) {
        ::rename(backups[done].c_str(), targets[done].c_str());
        backups[done].clear();
      } else if (!existed[done]) {
        ::unlink(targets[done].c_str());
      }
    }
    removeAll({temps.begin() + static_cast<std::ptrdiff_t>(k), temps.end()});
    removeAll(backups);
    fail(files[k].path, std::strerror(err));
  }
  removeAll(backups);
}

}  // namespace kine::formats
