// SPDX-License-Identifier: MIT
#include "frictionlab/io/files.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <string>

namespace frictionlab {
namespace fs = std::filesystem;

namespace {

volatile std::sig_atomic_t g_signal = 0;
std::atomic<int> g_scopes{0};
static_assert(std::atomic<int>::is_always_lock_free, "the signal handler reads g_scopes");

extern "C" void on_interrupt(int sig) {
  // Inside a write: note it, the writer cleans up and stops. Outside (nothing half-written), or
  // on a second signal: the default action, at once.
  if (g_scopes.load() > 0 && g_signal == 0) {
    g_signal = sig;
    return;
  }
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

std::string kind_of(fs::file_type t) {
  switch (t) {
    case fs::file_type::directory: return "a folder";
    case fs::file_type::symlink: return "a symbolic link";
    case fs::file_type::block: return "a block device";
    case fs::file_type::character: return "a character device";
    case fs::file_type::fifo: return "a fifo";
    case fs::file_type::socket: return "a socket";
    default: return "not a regular file";
  }
}

std::string errno_text(int e) { return std::strerror(e); }

std::atomic<unsigned> g_serial{0};

void json_string(std::string& out, std::string_view s) {
  out += '"';
  for (unsigned char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += static_cast<char>(c);
    } else if (c < 0x20 || c == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out += buf;
    } else {
      out += static_cast<char>(c);
    }
  }
  out += '"';
}

}  // namespace

void check_replaceable(const fs::path& path) {
  const std::string p = path.string();
  if (p.empty()) throw OutputRefused("an output file name is empty");
  if (p.back() == '/') throw OutputRefused("refusing to write '" + p + "': it names a folder, not a file");
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(path, ec);
  if (ec && st.type() != fs::file_type::not_found)
    throw OutputRefused("cannot check '" + p + "': " + ec.message());
  if (st.type() == fs::file_type::not_found || st.type() == fs::file_type::regular) return;
  throw OutputRefused("refusing to replace '" + p + "': it is " + kind_of(st.type()) +
                      "; frictionlab only replaces regular files (name a new file instead)");
}

TempFile::TempFile(fs::path target) : target_(std::move(target)) {
  for (int attempt = 0; attempt < 100; ++attempt) {
    tmp_ = target_;
    tmp_ += ".tmp." + std::to_string(::getpid()) + "." + std::to_string(g_serial++);
    fd_ = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
    if (fd_ >= 0) return;
    if (errno != EEXIST) break;
  }
  throw std::runtime_error("cannot write " + target_.string() + ": " + errno_text(errno));
}

TempFile::~TempFile() {
  if (fd_ >= 0) ::close(fd_);
  if (!committed_) ::unlink(tmp_.c_str());
}

void TempFile::write(std::string_view bytes) {
  while (!bytes.empty()) {
    const ::ssize_t n = ::write(fd_, bytes.data(), bytes.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error("cannot write " + target_.string() + ": " + errno_text(errno));
    }
    bytes.remove_prefix(static_cast<std::size_t>(n));
  }
}

void TempFile::commit(std::uintmax_t min_bytes) {
  throw_if_interrupted("writing " + target_.string());
  struct stat st{};
  if (::fstat(fd_, &st) != 0) throw std::runtime_error("cannot write " + target_.string() + ": " + errno_text(errno));
  if (static_cast<std::uintmax_t>(st.st_size) < min_bytes)
    throw std::runtime_error("cannot write " + target_.string() + ": " + std::to_string(st.st_size) + " of " +
                             std::to_string(min_bytes) + " bytes written (disk full?)");
  if (::fdatasync(fd_) != 0 && errno != EINVAL)
    throw std::runtime_error("cannot write " + target_.string() + ": " + errno_text(errno));
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) throw std::runtime_error("cannot write " + target_.string() + ": " + errno_text(errno));
  check_replaceable(target_);  // again: it may have appeared meanwhile
  if (::rename(tmp_.c_str(), target_.c_str()) != 0)
    throw std::runtime_error("cannot rename " + tmp_.string() + " to " + target_.string() + ": " + errno_text(errno));
  committed_ = true;
}

void write_file_atomic(const fs::path& path, std::string_view content) {
  check_replaceable(path);
  if (path.has_parent_path()) fs::create_directories(path.parent_path());
  WriteScope scope;
  TempFile tmp(path);
  tmp.write(content);
  tmp.commit(content.size());
}

void install_interrupt_handlers() {
  static const bool installed = [] {
    struct sigaction sa{};
    sa.sa_handler = on_interrupt;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = 0;  // no SA_RESTART: a wait for a child returns EINTR, and we stop it
    ::sigaction(SIGINT, &sa, nullptr);
    ::sigaction(SIGTERM, &sa, nullptr);
    return true;
  }();
  (void)installed;
}

bool interrupted() { return g_signal != 0; }
int interrupt_signal() { return g_signal; }
void clear_interrupt() { g_signal = 0; }

void throw_if_interrupted(std::string_view what) {
  if (g_signal == 0) return;
  throw Interrupted(std::string("interrupted (") + (g_signal == SIGINT ? "SIGINT" : "SIGTERM") + ") while " +
                    std::string(what) + "; its temporary files were removed");
}

WriteScope::WriteScope() { ++g_scopes; }
WriteScope::~WriteScope() { --g_scopes; }

void check_output_dir(const fs::path& dir) {
  if (dir.empty()) throw OutputRefused("the output folder name is empty");
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw OutputRefused("cannot create the output folder '" + dir.string() + "': " + ec.message());
  if (!fs::is_directory(dir, ec)) throw OutputRefused("the output folder '" + dir.string() + "' is not a folder");
  try {
    TempFile probe(dir / ".frictionlab.probe");
  } catch (const std::runtime_error& e) {
    throw OutputRefused("the output folder '" + dir.string() + "' is not writable (" + e.what() + ")");
  }
}

OutputLock::OutputLock(const fs::path& dir) {
  const fs::path lock = dir / ".frictionlab.lock";
  fd_ = ::open(lock.c_str(), O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0666);
  if (fd_ < 0) throw OutputRefused("cannot lock the output folder '" + dir.string() + "': " + errno_text(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int e = errno;
    ::close(fd_);
    fd_ = -1;
    if (e == EWOULDBLOCK)
      throw OutputRefused("another frictionlab run is writing to '" + dir.string() +
                          "' (it holds .frictionlab.lock there); wait for it or choose another --out");
    throw OutputRefused("cannot lock the output folder '" + dir.string() + "': " + errno_text(e));
  }
}

OutputLock::~OutputLock() {
  if (fd_ >= 0) ::close(fd_);  // releases the flock
}

void write_manifest(const fs::path& dir, const std::vector<fs::path>& files, std::string_view command) {
  std::string j = "{\n  \"tool\": \"frictionlab\",\n  \"command\": ";
  json_string(j, command);
  j += ",\n  \"files\": [";
  for (std::size_t i = 0; i < files.size(); ++i) {
    std::error_code ec;
    const fs::path full = dir / files[i];
    const auto st = fs::symlink_status(full, ec);
    if (ec || st.type() != fs::file_type::regular)
      throw std::runtime_error("manifest: " + full.string() + " was not written");
    j += i ? ",\n    {\"name\": " : "\n    {\"name\": ";
    json_string(j, files[i].generic_string());
    j += ", \"bytes\": " + std::to_string(fs::file_size(full)) + "}";
  }
  j += files.empty() ? "]\n}\n" : "\n  ]\n}\n";
  write_file_atomic(dir / "manifest.json", j);
}

void remove_manifest(const fs::path& dir) {
  const fs::path m = dir / "manifest.json";
  std::error_code ec;
  if (fs::symlink_status(m, ec).type() == fs::file_type::regular) fs::remove(m, ec);
}

}  // namespace frictionlab
