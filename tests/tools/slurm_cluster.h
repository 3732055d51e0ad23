// A real single-node Slurm cluster for one test: munged, slurmctld and slurmd (Debian's
// packages) started by the test itself in a temporary folder, on free ports, with SLURM_CONF
// pointing at its slurm.conf. Whatever it started (the daemons, and the job steps they leave
// behind, which become this process's children: it is made a child subreaper) is stopped and
// reaped when it goes out of scope, also when the test fails; the daemons also end should the
// test process die.
#pragma once

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <netinet/in.h>
#include <pwd.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

namespace kine_test {

// A command's output and exit status (stderr joined to stdout).
struct ShellResult {
  int status = -1;
  std::string out;
};

inline ShellResult shell(const std::string& command) {
  ShellResult r;
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return r;
  char buf[4096];
  std::size_t n;
  while ((n = fread(buf, 1, sizeof buf, pipe)) > 0) r.out.append(buf, n);
  const int raw = pclose(pipe);
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  return r;
}

// The full path of a program on PATH or in the sbin folders (a daemon may not be on a user's PATH).
inline std::string findProgram(const std::string& name) {
  std::string path = std::getenv("PATH") ? std::getenv("PATH") : "";
  path += ":/usr/sbin:/sbin:/usr/bin:/bin";
  std::stringstream folders(path);
  std::string folder;
  while (std::getline(folders, folder, ':')) {
    const std::string candidate = folder + "/" + name;
    if (!folder.empty() && ::access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  return "";
}

// A TCP port nothing listens on now (the kernel's choice for port 0).
inline int freePort() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) return -1;
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  socklen_t len = sizeof a;
  int port = -1;
  if (::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0 && ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) == 0) {
    port = ntohs(a.sin_port);
  }
  ::close(fd);
  return port;
}

inline std::string tail(const std::string& path, std::size_t bytes = 1500) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string s = ss.str();
  return s.size() > bytes ? s.substr(s.size() - bytes) : s;
}

class SlurmCluster {
 public:
  SlurmCluster() {
    ::prctl(PR_SET_CHILD_SUBREAPER, 1);
    start();
  }
  ~SlurmCluster() { stop(); }
  SlurmCluster(const SlurmCluster&) = delete;
  SlurmCluster& operator=(const SlurmCluster&) = delete;

  // Empty when the cluster is up; else what failed to start, with its log.
  const std::string& error() const { return error_; }
  const std::string& folder() const { return dir_; }
  std::string logs() const {
    std::string s;
    for (const char* name : {"munged.log", "slurmctld.log", "slurmd.log", "munged.out", "slurmctld.out", "slurmd.out"}) {
      s += std::string("--- ") + name + " ---\n" + tail(dir_ + "/" + name) + "\n";
    }
    return s;
  }

 private:
  struct Daemon {
    std::string name;
    pid_t pid = -1;
  };

  bool fail(const std::string& what) {
    error_ = what + "\n" + logs();
    return false;
  }

  // Starts `argv` with its output in DIR/NAME.out.
  bool spawn(const std::string& name, const std::vector<std::string>& argv) {
    const std::string out = dir_ + "/" + name + ".out";
    const pid_t parent = ::getpid();
    const pid_t pid = ::fork();
    if (pid < 0) return fail("cannot fork for " + name);
    if (pid == 0) {
      // Should the test process die without its teardown (a crash, a sanitizer's abort), the
      // kernel ends the daemon too (the job steps they started end with their jobs).
      ::prctl(PR_SET_PDEATHSIG, SIGTERM);
      if (::getppid() != parent) ::_exit(127);
      const int fd = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
      if (fd >= 0) {
        ::dup2(fd, 1);
        ::dup2(fd, 2);
      }
      const int null = ::open("/dev/null", O_RDONLY);
      if (null >= 0) ::dup2(null, 0);
      std::vector<char*> args;
      for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
      args.push_back(nullptr);
      ::execv(args[0], args.data());
      ::_exit(127);
    }
    daemons_.push_back({name, pid});
    return true;
  }

  bool alive(const Daemon& d) const { return ::waitpid(d.pid, nullptr, WNOHANG) == 0; }

  // Polls `ready` for up to `seconds`, failing early when the daemon has exited.
  template <class Ready>
  bool waitFor(const Daemon& d, double seconds, Ready ready) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < end) {
      if (ready()) return true;
      if (!alive(d)) return fail(d.name + " exited while starting");
      std::this_thread::sleep_for(std::chrono::milliseconds(250));
    }
    return fail(d.name + " did not become ready within " + std::to_string(static_cast<int>(seconds)) + " s");
  }

  bool start() {
    const std::string munged = findProgram("munged"), slurmctld = findProgram("slurmctld"), slurmd = findProgram("slurmd");
    for (const auto& [name, path] : {std::pair{"munged", munged}, {"slurmctld", slurmctld}, {"slurmd", slurmd},
                                     {"sbatch", findProgram("sbatch")}, {"squeue", findProgram("squeue")}}) {
      if (path.empty()) {
        error_ = std::string(name) + " is not installed (Debian packages munge, slurmctld, slurmd, slurm-client: scripts/install-deps.sh)";
        return false;
      }
    }
    std::string tmpl = std::filesystem::temp_directory_path().string() + "/kine_slurm_XXXXXX";
    if (!::mkdtemp(tmpl.data())) {
      error_ = "cannot make a temporary folder";
      return false;
    }
    dir_ = tmpl;
    for (const char* sub : {"state", "spool"}) std::filesystem::create_directories(dir_ + "/" + sub);

    // munge: a key of our own, the daemon's socket, pid and log files in the folder.
    const std::string key = dir_ + "/munge.key";
    {
      std::random_device rd;
      std::string bytes(1024, '\0');
      for (char& c : bytes) c = static_cast<char>(rd() & 0xff);
      const int fd = ::open(key.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0600);
      if (fd < 0 || ::write(fd, bytes.data(), bytes.size()) != static_cast<ssize_t>(bytes.size())) return fail("cannot write the munge key");
      ::close(fd);
    }
    socket_ = dir_ + "/munge.socket";
    if (!spawn("munged", {munged, "--foreground", "--force", "--key-file=" + key, "--socket=" + socket_, "--pid-file=" + dir_ + "/munged.pid",
                          "--log-file=" + dir_ + "/munged.log", "--seed-file=" + dir_ + "/munged.seed"})) {
      return false;
    }
    if (!waitFor(daemons_.back(), 30, [&] { return std::filesystem::exists(socket_); })) return false;

    const passwd* user = ::getpwuid(::geteuid());
    const std::string userName = user ? user->pw_name : "root";
    const int ctldPort = freePort();
    int slurmdPort = freePort();
    while (slurmdPort == ctldPort) slurmdPort = freePort();
    if (ctldPort <= 0 || slurmdPort <= 0) return fail("no free TCP port on 127.0.0.1");
    conf_ = dir_ + "/slurm.conf";
    std::ofstream conf(conf_);
    conf << "ClusterName=kinetest\n"
         << "SlurmctldHost=localhost\n"
         << "SlurmctldPort=" << ctldPort << "\n"
         << "SlurmdPort=" << slurmdPort << "\n"
         << "SlurmUser=" << userName << "\n"
         << "SlurmdUser=" << userName << "\n"
         << "AuthType=auth/munge\nCredType=cred/munge\n"
         << "AuthInfo=socket=" << socket_ << "\n"
         << "ProctrackType=proctrack/linuxproc\nTaskPlugin=task/none\n"
         << "SelectType=select/cons_tres\nSelectTypeParameters=CR_CPU\n"
         << "SchedulerType=sched/backfill\n"
         << "JobAcctGatherType=jobacct_gather/none\nAccountingStorageType=accounting_storage/none\nJobCompType=jobcomp/none\n"
         << "MpiDefault=none\nSwitchType=switch/none\nMailProg=/bin/true\n"
         << "ReturnToService=2\nSlurmdParameters=config_overrides\n"
         << "StateSaveLocation=" << dir_ << "/state\n"
         << "SlurmdSpoolDir=" << dir_ << "/spool\n"
         << "SlurmctldPidFile=" << dir_ << "/slurmctld.pid\n"
         << "SlurmdPidFile=" << dir_ << "/slurmd.pid\n"
         << "SlurmctldLogFile=" << dir_ << "/slurmctld.log\n"
         << "SlurmdLogFile=" << dir_ << "/slurmd.log\n"
         << "NodeName=localhost NodeAddr=127.0.0.1 CPUs=2 RealMemory=1000 State=UNKNOWN\n"
         << "PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP\n";
    conf.close();
    ::setenv("SLURM_CONF", conf_.c_str(), 1);

    if (!spawn("slurmctld", {slurmctld, "-D", "-i", "-f", conf_})) return false;
    if (!waitFor(daemons_.back(), 60, [] { return shell("scontrol ping").out.find("is UP") != std::string::npos; })) return false;
    if (!spawn("slurmd", {slurmd, "-D", "-N", "localhost", "-f", conf_})) return false;
    return waitFor(daemons_.back(), 90, [] {
      const std::string state = shell("sinfo -h -n localhost -o %t").out;
      return state.rfind("idle", 0) == 0 || state.rfind("mix", 0) == 0 || state.rfind("alloc", 0) == 0;
    });
  }

  static bool exited(pid_t pid, double seconds) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < end) {
      const pid_t r = ::waitpid(pid, nullptr, WNOHANG);
      if (r == pid || r < 0) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    return false;
  }

  static void terminate(pid_t pid) {
    ::kill(pid, SIGTERM);
    if (!exited(pid, 20)) {
      ::kill(pid, SIGKILL);
      exited(pid, 10);
    }
  }

  // This process's children now: the daemons, and orphans reparented to it (job steps, the
  // controller's script daemon).
  static std::vector<pid_t> children() {
    std::vector<pid_t> out;
    std::error_code ec;
    for (const auto& entry : std::filesystem::directory_iterator("/proc", ec)) {
      const std::string name = entry.path().filename().string();
      if (name.find_first_not_of("0123456789") != std::string::npos) continue;
      std::ifstream stat(entry.path() / "stat");
      std::string line;
      std::getline(stat, line);
      const std::size_t close = line.rfind(')');
      if (close == std::string::npos) continue;
      std::istringstream rest(line.substr(close + 2));
      char state = 0;
      pid_t ppid = 0;
      rest >> state >> ppid;
      if (ppid == ::getpid()) out.push_back(static_cast<pid_t>(std::stol(name)));
    }
    return out;
  }

  void stop() {
    if (!conf_.empty() && !daemons_.empty()) shell("scancel --quiet --user=$(id -un)");
    // The node daemon first (it ends its job steps), then the controller, then munge.
    for (auto it = daemons_.rbegin(); it != daemons_.rend(); ++it) terminate(it->pid);
    daemons_.clear();
    for (int round = 0; round < 3; ++round) {
      const std::vector<pid_t> left = children();
      if (left.empty()) break;
      for (const pid_t pid : left) terminate(pid);
    }
    if (!dir_.empty() && std::getenv("KINE_KEEP_SLURM") == nullptr) {
      std::error_code ec;
      std::filesystem::remove_all(dir_, ec);
    }
  }

  std::string dir_, conf_, socket_, error_;
  std::vector<Daemon> daemons_;
};

}  // namespace kine_test
