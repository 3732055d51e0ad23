// What an interrupted command takes back. Ctrl-C (SIGINT), SIGTERM and SIGHUP end a process
// where it stands, which would leave the hidden temporaries of formats/atomic_file.h and the
// folders a command made for its outputs. The paths listed here are removed by the signal
// handler (files unlinked, then folders removed if they are empty by then), which then ends
// the process by the same signal, so that the shell sees it interrupted. A temporary left by
// a process killed outright (SIGKILL, a crash) is removed by the next command that writes
// in its folder (removeStaleTemporaries).
#pragma once

#include <string>

namespace kine::formats {

// Lists `path` to be removed if the process is interrupted: a file, or a folder removed only
// if it is empty then. Returns false (nothing listed) when the list is full (256 paths at
// once) or the path is longer than PATH_MAX; the next command's stale cleanup is then the
// only one. Thread-safe.
bool removeOnInterrupt(const std::string& path, bool folder = false);
// Takes `path` off the list (it was renamed into place, removed, or is to stay).
void keepOnInterrupt(const std::string& path);

// True once an interrupt is being handled: a file created (and listed) just then is to be
// removed by its writer, since the handler may have looked at the list before it existed.
bool interrupted();

// Installs the handlers for SIGINT, SIGTERM and SIGHUP; once, from main.
void installInterruptCleanup();

// The temporaries atomic_file writes, ".NAME.kine-tmp-PID-N" and ".NAME.kine-old-PID-N", in
// `folder` whose process is no longer running: removes them and returns how many. Those of a
// running process (another kine writing there now) are left alone.
int removeStaleTemporaries(const std::string& folder);

}  // namespace kine::formats
