// SPDX-License-Identifier: MIT
#pragma once
// Running another program without a shell: an argument vector (argv[0] searched on PATH), never a
// command line, so no user string is ever parsed by /bin/sh. Its stdin and stdout are file
// descriptors we opened (files we made); its stderr is captured (the first 4 KiB). More of our
// descriptors can be handed to it as its 3, 4, ... (it then opens them as /dev/fd/3, ...).
#include <string>
#include <vector>

namespace frictionlab {

struct ProcessResult {
  bool started = false;   // false: the program could not be run (not found, ...), see `error`
  int exit_code = -1;     // when it exited normally
  int signal = 0;         // when a signal ended it
  bool interrupted = false;  // we stopped it because SIGINT/SIGTERM reached us (files.hpp)
  std::string error;      // its stderr (truncated), or why it could not be started
  bool ok() const { return started && signal == 0 && exit_code == 0 && !interrupted; }
};

// stdin_fd / stdout_fd: -1 for /dev/null; extra_fds[i] becomes the program's descriptor 3 + i.
// Waits for the program; when we are interrupted (frictionlab::interrupted()) while it runs, it
// is sent SIGTERM and reported `interrupted`.
ProcessResult run_program(const std::vector<std::string>& argv, int stdin_fd, int stdout_fd,
                          const std::vector<int>& extra_fds = {});

}  // namespace frictionlab
