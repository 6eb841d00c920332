// SPDX-License-Identifier: MIT
#pragma once
// Output files are whole or absent. Every file is written to a temporary name beside the target
// (`<name>.tmp.<pid>`, created exclusively, never following a symlink), checked, and renamed into
// place, so a failed or interrupted run never leaves a half-written file under the final name;
// on any failure the temporary file is removed.
//
// Only regular files are ever replaced: a target that exists and is a symlink, a device node, a
// fifo, a socket or a folder is refused (OutputRefused) before anything is written, so
// `identify --yaml /dev/null` run as root leaves /dev/null alone.
//
// Interruption: install_interrupt_handlers() makes SIGINT and SIGTERM set a flag while a
// WriteScope is alive (and keep their default action, terminating at once, outside one, when
// nothing is half-written). Writers poll the flag between steps and throw Interrupted; their
// temporary files are removed by ordinary unwinding, off the signal handler.
//
// A run's output folder: check_output_dir() (before simulating: creatable, a folder, writable),
// OutputLock (one frictionlab writing a folder at a time), and a manifest naming the files the
// run wrote, written last (write_manifest), so a folder's consistent set is the one its manifest
// names; remove_manifest() at the start of a run's writes withdraws the previous run's claim.
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace frictionlab {

// The target cannot be written as asked (not a regular file, empty name, not a folder, locked by
// another run). The command line maps it to exit status 2 (bad input).
struct OutputRefused : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A SIGINT or SIGTERM arrived during a write; the command line maps it to exit status 130.
struct Interrupted : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Throws OutputRefused when `path` is empty, names a folder, or exists and is not a regular file
// (symlinks are not followed: a symlink is refused).
void check_replaceable(const std::filesystem::path& path);

// A temporary file beside `target`, created with O_EXCL | O_NOFOLLOW. commit() checks it holds
// at least `min_bytes`, flushes it to disk and renames it to the target (throwing, and removing
// it, on failure); the destructor removes it unless committed.
class TempFile {
 public:
  explicit TempFile(std::filesystem::path target);
  ~TempFile();
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  int fd() const { return fd_; }
  const std::filesystem::path& path() const { return tmp_; }
  const std::filesystem::path& target() const { return target_; }
  void write(std::string_view bytes);  // throws std::runtime_error naming the target (disk full?)
  void commit(std::uintmax_t min_bytes = 0);

 private:
  std::filesystem::path target_, tmp_;
  int fd_ = -1;
  bool committed_ = false;
};

// Throws std::runtime_error naming the path when the file cannot be written, OutputRefused (see
// check_replaceable), Interrupted.
void write_file_atomic(const std::filesystem::path& path, std::string_view content);

// Interruption (see the header comment). install is idempotent.
void install_interrupt_handlers();
bool interrupted();                 // a signal arrived inside a WriteScope
int interrupt_signal();             // which one (0 when none)
void clear_interrupt();             // forget it (a program that handled it, and tests)
void throw_if_interrupted(std::string_view what);  // throws Interrupted("interrupted (SIGINT) while ...")
class WriteScope {
 public:
  WriteScope();
  ~WriteScope();
  WriteScope(const WriteScope&) = delete;
  WriteScope& operator=(const WriteScope&) = delete;
};

// Creates `dir` (and parents) and checks that it is a folder we can create files in, before any
// long computation. Throws OutputRefused naming the folder and the reason.
void check_output_dir(const std::filesystem::path& dir);

// An exclusive advisory lock (flock) on `<dir>/.frictionlab.lock`, held while the object lives.
// Throws OutputRefused when another process holds it.
class OutputLock {
 public:
  explicit OutputLock(const std::filesystem::path& dir);
  ~OutputLock();
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;

 private:
  int fd_ = -1;
};

// `<dir>/manifest.json`: {"tool", "command", "files": [{"name", "bytes"}...]} for the files
// named (relative to dir; each must exist as a regular file), written atomically, last.
void write_manifest(const std::filesystem::path& dir, const std::vector<std::filesystem::path>& files,
                    std::string_view command);
void remove_manifest(const std::filesystem::path& dir);

}  // namespace frictionlab
