// SPDX-License-Identifier: MIT
#pragma once
// Running programs from the tests: always from an argument vector (fork + execve, never a shell),
// so hostile paths and values reach the program byte for byte. stdout and stderr go to files.
#include <sys/types.h>

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace frictionlab::test_support {

// A file's bytes ("" when it cannot be read).
std::string slurp(const std::filesystem::path& p);

// How a child ended: its exit code, or kSignalled + the signal that killed it (so that "exit 130"
// and "killed by SIGINT" stay apart).
inline constexpr int kSignalled = 1000;

struct Spawn {
  std::vector<std::string> argv;  // argv[0]: a path, or a name looked up in PATH
  std::filesystem::path cwd;      // the child's working folder (empty: ours)
  std::string path_prefix;        // prepended to the child's PATH (a fake program)
  long file_size_limit = -1;      // RLIMIT_FSIZE in bytes (a full disk); -1: none
  std::filesystem::path out, err; // where stdout and stderr go (empty: cwd/stdout.txt, cwd/stderr.txt)
  bool new_session = false;       // setsid(): the session id is the child's pid
};

struct Result {
  int status = -1;
  std::string out, err;
};

struct Child {
  pid_t pid = -1;
  std::filesystem::path out, err;
};

// Starts the program (the test fails when it cannot); the environment is ours at this moment.
Child start(const Spawn& s);
// Waits for the child: exit code or kSignalled + signal.
int wait_status(pid_t pid);
// Waits and reads what the child wrote.
Result finish(const Child& c);
// start + finish.
Result run(const Spawn& s);

// A fresh, empty folder temp/frictionlab_<test suite>_<name>_<pid> (what was there is removed).
std::filesystem::path scratch(const std::string& name);

// The command line (the FRICTIONLAB_CLI binary) with args, stdout.txt and stderr.txt in dir
// (created when missing).
Result cli(std::vector<std::string> args, const std::filesystem::path& dir);

// Starts the program, checks `started` every 25 ms (for at most 10 s), then sends `sig` (also
// when `started` never held, so the test still ends) and fails the test unless the program
// stops within 10 s with exit 130 and says "interrupted (SIGINT)" or "(SIGTERM)". Returns what
// it wrote, for the caller's own checks of what it left behind.
Result expect_interrupted_with_exit_130(const Spawn& s, const std::function<bool()>& started, int sig);

// Peak memory [kB] (ru_maxrss) of a forked child that runs `body` and exits with its return
// value (4 when it throws); the test fails unless that is 0. The child starts from this
// process's resident pages, so read nothing large between two measurements. stdout goes to
// /dev/null in the child.
double child_peak_kB(const std::function<int()>& body);

}  // namespace frictionlab::test_support
