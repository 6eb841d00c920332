// SPDX-License-Identifier: MIT
#include "support/process.hpp"

#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <thread>

extern char** environ;

namespace frictionlab::test_support {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

fs::path scratch(const std::string& name) {
  const auto* test = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string suite = test ? test->test_suite_name() : "outside_a_test";
  const fs::path p = fs::temp_directory_path() / ("frictionlab_" + suite + "_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

Result cli(std::vector<std::string> args, const fs::path& dir) {
  fs::create_directories(dir);
  args.insert(args.begin(), FRICTIONLAB_CLI);
  Spawn s;
  s.argv = std::move(args);
  s.out = dir / "stdout.txt";
  s.err = dir / "stderr.txt";
  return run(s);
}

Child start(const Spawn& s) {
  Child c;
  if (s.argv.empty()) {
    ADD_FAILURE() << "no program to start";
    return c;
  }
  c.out = s.out.empty() ? s.cwd / "stdout.txt" : s.out;
  c.err = s.err.empty() ? s.cwd / "stderr.txt" : s.err;
  // Everything the child needs is built before fork (after it, only async-signal-safe calls).
  std::vector<std::string> args = s.argv;
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<std::string> env;
  const char* path = std::getenv("PATH");
  for (char** e = environ; *e; ++e)
    if (std::string(*e).rfind("PATH=", 0) != 0) env.emplace_back(*e);
  env.push_back("PATH=" + (s.path_prefix.empty() ? std::string() : s.path_prefix + ":") + (path ? path : "/usr/bin:/bin"));
  std::vector<char*> envp;
  for (auto& e : env) envp.push_back(e.data());
  envp.push_back(nullptr);
  const std::string out = c.out.string(), err = c.err.string(), cwd = s.cwd.string();
  const bool search = args[0].find('/') == std::string::npos;
  c.pid = ::fork();
  if (c.pid == 0) {
    if (s.new_session) ::setsid();
    if (!cwd.empty() && ::chdir(cwd.c_str()) != 0) ::_exit(120);
    const int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (o < 0 || e < 0) ::_exit(121);
    ::dup2(o, 1);
    ::dup2(e, 2);
    if (s.file_size_limit >= 0) {
      std::signal(SIGXFSZ, SIG_IGN);  // writes past the limit fail with EFBIG instead
      const rlimit rl{static_cast<rlim_t>(s.file_size_limit), static_cast<rlim_t>(s.file_size_limit)};
      ::setrlimit(RLIMIT_FSIZE, &rl);
    }
    if (search)
      ::execvpe(argv[0], argv.data(), envp.data());
    else
      ::execve(argv[0], argv.data(), envp.data());
    ::_exit(122);
  }
  EXPECT_GT(c.pid, 0) << "cannot start " << args[0];
  return c;
}

int wait_status(pid_t pid) {
  int st = 0;
  if (::waitpid(pid, &st, 0) != pid) return -1;
  return WIFEXITED(st) ? WEXITSTATUS(st) : kSignalled + WTERMSIG(st);
}

Result expect_interrupted_with_exit_130(const Spawn& s, const std::function<bool()>& started, int sig) {
  const Child c = start(s);
  bool ready = false;
  for (int i = 0; i < 400 && !ready; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
    ready = started();
  }
  EXPECT_TRUE(ready) << "the program did not reach the state the signal is meant to interrupt";
  ::kill(c.pid, sig);
  const auto t0 = std::chrono::steady_clock::now();
  Result r = finish(c);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(10)) << "stopped at the next row";
  EXPECT_EQ(r.status, 130) << r.err;
  EXPECT_NE(r.err.find(sig == SIGINT ? "interrupted (SIGINT)" : "interrupted (SIGTERM)"), std::string::npos) << r.err;
  return r;
}

Result finish(const Child& c) {
  Result r;
  if (c.pid <= 0) return r;
  r.status = wait_status(c.pid);
  r.out = slurp(c.out);
  r.err = slurp(c.err);
  return r;
}

Result run(const Spawn& s) { return finish(start(s)); }

double child_peak_kB(const std::function<int()>& body) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int null = ::open("/dev/null", O_WRONLY);
    if (null >= 0) ::dup2(null, 1);
    try {
      ::_exit(body());
    } catch (...) {
      ::_exit(4);
    }
  }
  int status = 0;
  rusage ru{};
  EXPECT_EQ(::wait4(pid, &status, 0, &ru), pid);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "child status " << status;
  return static_cast<double>(ru.ru_maxrss);
}

}  // namespace frictionlab::test_support
