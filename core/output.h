#pragma once
// The one output helper: every file or folder mubench writes goes through it,
// so that an output replaces only what mubench itself wrote, atomically, and
// never leaves a temporary behind (docs/outputs.md, ../shared/spec/cli.md).
//
// OutputFile (estimate, observe, simulate, gate baselines):
//   "-"                 standard output
//   device, FIFO        written through, never replaced
//   symlink             followed; its target is replaced in the target's folder
//   folder              refused
//   regular or absent   written to a temporary beside it, renamed over it at Commit
// OutputFolder (run, merge):
//   absent, empty, or a folder carrying the marker `.mubench-results`: replaced
//   a non-empty folder without the marker, a regular file: refused unless force
//   a special file, the working folder or one of its parents: always refused
//   a folder whose marker names another kind (a dashboard at a run's --out):
//   refused unless force; the check runs again at Commit, so a folder that
//   appeared meanwhile is not replaced (the new output is kept beside it)
//   Replacement swaps the folders atomically (renameat2 RENAME_EXCHANGE where
//   the file system has it, else the old one is renamed aside and removed only
//   after the new one is in place). A lock file beside the output (removed
//   when done) keeps two runs from racing; temporaries are named host + pid + random, removed on
//   every failure path and on SIGINT/SIGTERM (InstallSignalCleanup), and stale
//   ones (same host, pid gone) are removed by the next run.
// Errors are InputErrors naming the path and the system's reason.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

namespace mubench {

class OutputFile {
 public:
  explicit OutputFile(const std::string& path);
  ~OutputFile();  ///< removes the temporary unless committed
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  void Write(std::string_view bytes);
  /// Flushes, checks, and renames the temporary over the target.
  void Commit();
  const std::string& path() const { return path_; }

 private:
  void Fail(const std::string& what, int err);
  std::string path_, target_, tmp_;
  std::FILE* f_ = nullptr;
  bool through_ = false, committed_ = false;
};

/// Writes `bytes` to `path` through an OutputFile.
void WriteOutputFile(const std::string& path, std::string_view bytes);

class OutputFolder {
 public:
  /// `kind` names what the folder holds ("results": run and merge;
  /// "dashboard": report; "compare", "split-gap": compare): its marker
  /// records it, and a folder marked with another kind is not replaced
  /// without force.
  OutputFolder(const std::string& path, bool force, std::string kind = "results");
  ~OutputFolder();  ///< removes the temporary folder unless committed
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  /// Writes a file at `relative` (a path of safe components) inside the new folder.
  void Write(const std::string& relative, std::string_view bytes);
  /// Appends `bytes` to a file inside the new folder, creating it when
  /// absent (a large file written in pieces, never held whole).
  void Append(const std::string& relative, std::string_view bytes);
  /// Writes the marker and swaps the new folder into place.
  void Commit(const std::string& marker_text);
  const std::filesystem::path& target() const { return target_; }

 private:
  void Put(const std::string& relative, std::string_view bytes, const char* mode);
  /// Why the folder now at the target may not be replaced (empty: it may).
  std::string Refusal(bool force) const;
  std::string kind_;
  std::optional<std::pair<unsigned long, unsigned long>> forced_;  ///< (device, inode) --force was given for
  std::filesystem::path target_, tmp_, lock_path_;
  int lock_fd_ = -1;
  bool committed_ = false;
};

/// Creates the folders above `path` that are missing, for a file that another
/// library writes in place (the SQLite history); InputError naming the folder.
void CreateParentFolders(const std::string& path);

inline constexpr const char* kResultsMarker = ".mubench-results";

/// A label as one safe file-name component: letters, digits, '.', '-', '_'
/// kept, everything else '_'; never empty, ".", or "..".
std::string SafeFileName(std::string_view label);

/// Blocks SIGINT, SIGTERM and SIGHUP in the calling thread (so in every
/// thread it starts later) and waits for them on a helper thread that puts
/// old results set aside back, removes the temporaries and locks of live
/// outputs and exits with 128 + the signal number; ignores SIGPIPE, so that
/// a closed pipe is a write error.
void InstallSignalCleanup();

}  // namespace mubench
