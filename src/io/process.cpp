// SPDX-License-Identifier: MIT
#include "frictionlab/io/process.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>

#include "frictionlab/io/files.hpp"

extern char** environ;

namespace frictionlab {

ProcessResult run_program(const std::vector<std::string>& argv, int stdin_fd, int stdout_fd,
                          const std::vector<int>& extra_fds) {
  ProcessResult r;
  if (argv.empty()) {
    r.error = "no program named";
    return r;
  }
  std::FILE* err = std::tmpfile();  // unnamed: nothing to clean up, nothing to collide with
  if (!err) {
    r.error = std::string("cannot create a temporary file: ") + std::strerror(errno);
    return r;
  }
  const int null_fd = ::open("/dev/null", O_RDWR | O_CLOEXEC);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, stdin_fd >= 0 ? stdin_fd : null_fd, 0);
  posix_spawn_file_actions_adddup2(&actions, stdout_fd >= 0 ? stdout_fd : null_fd, 1);
  posix_spawn_file_actions_adddup2(&actions, fileno(err), 2);
  // The child's dup2 calls run in order: each source is first copied above every target
  // (3 .. 3 + n - 1), so that no earlier dup2 overwrites a later one's source. The copies are
  // close-on-exec; the targets are not.
  std::vector<int> sources;
  for (std::size_t i = 0; i < extra_fds.size(); ++i) {
    const int copy = ::fcntl(extra_fds[i], F_DUPFD_CLOEXEC, static_cast<int>(3 + extra_fds.size()));
    if (copy < 0) {
      r.error = std::string("cannot pass a file to ") + argv[0] + ": " + std::strerror(errno);
      break;
    }
    sources.push_back(copy);
    posix_spawn_file_actions_adddup2(&actions, copy, static_cast<int>(3 + i));
  }
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  ::pid_t pid = 0;
  const bool passed = sources.size() == extra_fds.size();  // else r.error says why
  const int rc = passed ? ::posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ) : 0;
  posix_spawn_file_actions_destroy(&actions);
  if (null_fd >= 0) ::close(null_fd);
  for (int fd : sources) ::close(fd);
  if (!passed) {
    std::fclose(err);
    return r;
  }
  if (rc != 0) {
    std::fclose(err);
    r.error = "cannot run " + argv[0] + ": " + std::strerror(rc);
    return r;
  }
  r.started = true;
  int status = 0;
  bool stopped = false;
  for (;;) {
    const ::pid_t w = ::waitpid(pid, &status, 0);
    if (w == pid) break;
    if (w < 0 && errno != EINTR) {
      r.error = std::string("waiting for ") + argv[0] + ": " + std::strerror(errno);
      break;
    }
    if (interrupted() && !stopped) {
      ::kill(pid, SIGTERM);
      stopped = true;
    }
  }
  r.interrupted = stopped || interrupted();
  if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
  std::rewind(err);
  char buf[4096];
  const std::size_t n = std::fread(buf, 1, sizeof buf, err);
  r.error.append(buf, n);
  if (n == sizeof buf) r.error += "...";
  std::fclose(err);
  if (r.error.empty() && r.signal) r.error = argv[0] + " was ended by signal " + std::to_string(r.signal);
  return r;
}

}  // namespace frictionlab
