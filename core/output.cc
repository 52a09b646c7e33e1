#include "core/output.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <thread>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/error.h"

namespace fs = std::filesystem;

namespace mubench {

namespace {

// Temporaries of live outputs, removed by the signal thread.
std::mutex& RegistryMutex() {
  static std::mutex m;
  return m;
}
std::set<std::string>& Registry() {
  static std::set<std::string> r;
  return r;
}
// Old results set aside by the fallback replacement, and where they belong:
// a signal between its two renames puts them back instead of removing them.
std::map<std::string, std::string>& Restores() {
  static std::map<std::string, std::string> r;
  return r;
}
void Register(const fs::path& p) {
  std::lock_guard<std::mutex> lock(RegistryMutex());
  Registry().insert(p.string());
}
void Unregister(const fs::path& p) {
  std::lock_guard<std::mutex> lock(RegistryMutex());
  Registry().erase(p.string());
}
void UnregisterRestore(const fs::path& p) {
  std::lock_guard<std::mutex> lock(RegistryMutex());
  Restores().erase(p.string());
}

// A name's stem in the names of its temporaries and its lock: the name itself,
// or where it is long, its first 100 bytes and a hash of the rest, so that a
// temporary's name stays within NAME_MAX (255) for any name that fits.
std::string Stem(const std::string& name) {
  if (name.size() <= 120) return name;
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a
  for (unsigned char c : name) h = (h ^ c) * 1099511628211ull;
  return fmt::format("{}-{:016x}", name.substr(0, 100), h);
}

std::string Host() {
  char buf[256] = {};
  if (gethostname(buf, sizeof buf - 1) != 0) return "host";
  std::string h(buf);
  for (auto& c : h)
    if (c == '~' || c == '/') c = '_';
  return h.empty() ? "host" : h;
}

// .NAME.mubench-KIND~HOST~PID~UNIQUE: the host and pid tell a later run
// whether the writer is gone.
fs::path Temporary(const fs::path& parent, const std::string& name, const char* kind) {
  static std::atomic<unsigned long long> counter{0};
  const auto ns = std::chrono::steady_clock::now().time_since_epoch().count();
  return parent / fmt::format(".{}.mubench-{}~{}~{}~{}{}", Stem(name), kind, Host().substr(0, 64), getpid(), counter++, ns % 1000000007);
}

// Removes temporaries of `name` in `parent` left by a mubench on this host
// whose process is gone (SIGKILL, power loss).
void RemoveStale(const fs::path& parent, const std::string& name) {
  std::error_code ec;
  const std::string host = Host().substr(0, 64);
  for (const char* kind : {"tmp", "old"}) {
    const std::string prefix = fmt::format(".{}.mubench-{}~", Stem(name), kind);
    for (fs::directory_iterator it(parent, ec), end; !ec && it != end; it.increment(ec)) {
      const std::string leaf = it->path().filename().string();
      if (leaf.rfind(prefix, 0) != 0) continue;
      const std::string rest = leaf.substr(prefix.size());
      const auto a = rest.find('~');
      const auto b = a == std::string::npos ? a : rest.find('~', a + 1);
      if (b == std::string::npos || rest.substr(0, a) != host) continue;
      const long pid = std::strtol(rest.substr(a + 1, b - a - 1).c_str(), nullptr, 10);
      if (pid <= 0 || (kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH)) continue;
      std::error_code rm;
      if (std::string(kind) == "old" && !fs::exists(fs::symlink_status(parent / name, rm)))
        fs::rename(it->path(), parent / name, rm);  // interrupted between moving the old results aside and the new in
      else
        fs::remove_all(it->path(), rm);
    }
  }
}

[[noreturn]] void Throw(const std::string& path, const std::string& what, int err) {
  throw InputError(err ? fmt::format("{}: {}: {}", path, what, std::strerror(err)) : fmt::format("{}: {}", path, what));
}

bool IsSpecial(const fs::file_status& s) {
  return fs::is_character_file(s) || fs::is_block_file(s) || fs::is_fifo(s) || fs::is_socket(s);
}

}  // namespace

std::string SafeFileName(std::string_view label) {
  std::string out;
  for (char c : label) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' || c == '-' || c == '_';
    out += ok ? c : '_';
  }
  if (out.empty() || out == "." || out == "..") out = "_" + out;
  return out;
}

// ---- OutputFile ----

OutputFile::OutputFile(const std::string& path) : path_(path) {
  if (path.empty()) throw InputError("--out: expected a file name");
  if (path == "-") {
    f_ = stdout;
    through_ = true;
    return;
  }
  std::error_code ec;
  fs::path target(path);
  // A link stays; its target is replaced (or created, where the link dangles),
  // followed one link at a time so that a dangling one is followed too.
  for (int hops = 0; fs::is_symlink(fs::symlink_status(target, ec)); ++hops) {
    if (hops == 40) Throw(path, "too many levels of symbolic links", ELOOP);
    const fs::path to = fs::read_symlink(target, ec);
    if (ec) Throw(path, "cannot resolve the link", ec.value());
    target = to.is_absolute() ? to : target.parent_path() / to;
  }
  ec.clear();
  const auto st = fs::status(target, ec);
  if (fs::is_directory(st)) Throw(path, "is a folder; expected a file name", 0);
  if (IsSpecial(st)) {
    // A device or FIFO is written through, never replaced by a regular file.
    f_ = std::fopen(target.c_str(), "wb");
    if (!f_) Throw(path, "cannot open for writing", errno);
    through_ = true;
    target_ = target.string();
    return;
  }
  fs::path parent = target.parent_path();
  if (parent.empty()) parent = ".";
  fs::create_directories(parent, ec);
  if (ec) Throw(parent.string(), "cannot create folder", ec.value());
  RemoveStale(parent, target.filename().string());
  target_ = target.string();
  const fs::path tmp = Temporary(parent, target.filename().string(), "tmp");
  tmp_ = tmp.string();
  Register(tmp);
  f_ = std::fopen(tmp_.c_str(), "wbx");
  if (!f_) {
    const int err = errno;
    Unregister(tmp);
    Throw(path, "cannot write file", err);
  }
  // The replacement keeps the file's permissions (a 0600 file stays 0600).
  struct stat old {};
  if (::stat(target_.c_str(), &old) == 0 && S_ISREG(old.st_mode)) fchmod(fileno(f_), old.st_mode & 07777);
}

OutputFile::~OutputFile() {
  if (committed_) return;
  if (f_ && f_ != stdout && !through_) std::fclose(f_);
  if (f_ && through_ && f_ != stdout) std::fclose(f_);
  if (!tmp_.empty()) {
    std::error_code ec;
    fs::remove(tmp_, ec);
    Unregister(tmp_);
  }
}

void OutputFile::Fail(const std::string& what, int err) {
  if (f_ && f_ != stdout) std::fclose(f_);
  f_ = nullptr;
  if (!tmp_.empty()) {
    std::error_code ec;
    fs::remove(tmp_, ec);
    Unregister(tmp_);
    tmp_.clear();
  }
  committed_ = true;  // nothing left to clean
  Throw(path_, what, err);
}

void OutputFile::Write(std::string_view bytes) {
  if (!f_) Throw(path_, "write after close", 0);
  if (!bytes.empty() && std::fwrite(bytes.data(), 1, bytes.size(), f_) != bytes.size()) Fail("write failed", errno);
}

void OutputFile::Commit() {
  if (committed_) return;
  if (std::fflush(f_) != 0 || std::ferror(f_)) Fail("write failed", errno ? errno : EIO);
  if (f_ == stdout) {
    committed_ = true;
    return;
  }
  if (!through_ && fsync(fileno(f_)) != 0 && errno != EINVAL) Fail("write failed", errno);
  if (std::fclose(f_) != 0) {
    f_ = nullptr;
    Fail("write failed", errno);
  }
  f_ = nullptr;
  if (!through_) {
    if (std::rename(tmp_.c_str(), target_.c_str()) != 0) Fail("cannot replace the file", errno);
    Unregister(tmp_);
    tmp_.clear();
  }
  committed_ = true;
}

void WriteOutputFile(const std::string& path, std::string_view bytes) {
  OutputFile f(path);
  f.Write(bytes);
  f.Commit();
}

void CreateParentFolders(const std::string& path) {
  const fs::path parent = fs::path(path).parent_path();
  if (parent.empty()) return;
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (ec) Throw(parent.string(), "cannot create folder", ec.value());
}

// ---- OutputFolder ----

// The kind a marked folder's marker names ("results" where it names none: run
// and merge wrote markers without a kind before there were other kinds).
static std::string MarkerKind(const fs::path& dir) {
  std::ifstream in(dir / kResultsMarker, std::ios::binary);
  std::string text(4096, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(in.gcount()));
  const auto j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_object() && j.contains("kind") && j["kind"].is_string()) return j["kind"].get<std::string>();
  if (j.is_object() && j.value("written_by", "") == "mubench compare") return "compare";
  return "results";
}

std::string OutputFolder::Refusal(bool force) const {
  std::error_code ec;
  const auto st = fs::symlink_status(target_, ec);
  if (!fs::exists(st)) return "";
  if (fs::is_directory(st)) {
    if (fs::is_empty(target_, ec)) return "";
    if (fs::exists(target_ / kResultsMarker, ec)) {
      const std::string other = MarkerKind(target_);
      if (other == kind_ || force) return "";
      return fmt::format("is a mubench {} folder, not a {} folder; refusing to replace it (--force to override)", other, kind_);
    }
    if (force) return "";
    return fmt::format("folder is not empty and not a mubench results folder (no {}); refusing to replace it (--force to override)",
                       kResultsMarker);
  }
  if (fs::is_regular_file(st)) return force ? "" : "is a file mubench did not write; refusing to replace it (--force to override)";
  if (fs::is_symlink(st)) return "is a symbolic link to nothing; refusing to replace it";
  return "is a special file (device, FIFO or socket); refusing to replace it";
}

OutputFolder::OutputFolder(const std::string& path, bool force, std::string kind) : kind_(std::move(kind)) {
  if (path.empty()) throw InputError("--out: expected a folder name");
  if (path == "-") throw InputError("--out -: a results folder cannot go to standard output");
  std::error_code ec;
  fs::path p = fs::absolute(fs::path(path), ec);
  if (ec) Throw(path, "cannot resolve", ec.value());
  p = fs::weakly_canonical(p, ec);  // symlinks followed, '.', '..' and trailing slashes gone
  if (ec) Throw(path, "cannot resolve", ec.value());
  while (p.filename().empty() && p.has_parent_path() && p != p.parent_path()) p = p.parent_path();
  if (p == p.root_path() || p.filename().empty()) Throw(path, "refusing to replace the root folder", 0);
  const fs::path cwd = fs::weakly_canonical(fs::current_path(ec), ec);
  if (!ec) {
    auto rel = cwd.lexically_relative(p);
    if (!rel.empty() && *rel.begin() != "..") Throw(path, "is the working folder or one of its parents; refusing to replace it", 0);
  }
  target_ = p;
  if (const std::string why = Refusal(force); !why.empty()) Throw(path, why, 0);
  // What --force was given for: the folder as it is now. One that appears or
  // is replaced while the run goes on is checked again at Commit without it.
  struct stat now {};
  if (force && ::lstat(p.c_str(), &now) == 0) forced_ = {now.st_dev, now.st_ino};
  const fs::path parent = p.parent_path();
  fs::create_directories(parent, ec);
  if (ec) Throw(parent.string(), "cannot create folder", ec.value());
  const std::string name = p.filename().string();
  // Two runs into one folder would race: an exclusive lock on a file beside
  // it, removed when the output is done. After taking the lock, the file must
  // still be the one at that name (another run may have removed it meanwhile).
  lock_path_ = parent / fmt::format(".{}.mubench-lock", Stem(name));
  for (int attempt = 0; attempt < 5 && lock_fd_ < 0; ++attempt) {
    const int fd = ::open(lock_path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) Throw(lock_path_.string(), "cannot create the lock file", errno);
    if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int err = errno;
      if (err == EWOULDBLOCK) {
        ::close(fd);
        Throw(path, "another mubench is writing this folder now", 0);
      }
      std::cerr << fmt::format("mubench: warning: {}: cannot lock ({}); going on without a lock\n", lock_path_.string(),
                               std::strerror(err));
      lock_fd_ = fd;
      break;
    }
    struct stat a {}, b {};
    if (fstat(fd, &a) == 0 && ::stat(lock_path_.c_str(), &b) == 0 && a.st_ino == b.st_ino && a.st_dev == b.st_dev) {
      lock_fd_ = fd;
    } else {
      ::close(fd);  // removed by the run that held it: take the new one
    }
  }
  if (lock_fd_ < 0) Throw(path, "cannot take the lock (it keeps changing)", 0);
  Register(lock_path_);  // a signal removes it too
  try {
    RemoveStale(parent, name);
    tmp_ = Temporary(parent, name, "tmp");
    Register(tmp_);
    if (!fs::create_directory(tmp_, ec) || ec) {
      const int err = ec.value();
      Unregister(tmp_);
      Throw(tmp_.string(), "cannot create folder", err);
    }
  } catch (...) {
    // No destructor runs for a constructor that throws: the lock goes here.
    ::unlink(lock_path_.c_str());
    ::close(lock_fd_);
    Unregister(lock_path_);
    throw;
  }
}

OutputFolder::~OutputFolder() {
  if (!committed_ && !tmp_.empty()) {
    std::error_code ec;
    fs::remove_all(tmp_, ec);
    Unregister(tmp_);
  }
  if (lock_fd_ >= 0) {
    ::unlink(lock_path_.c_str());  // while still holding it; a waiter re-checks the inode
    ::close(lock_fd_);
    Unregister(lock_path_);
  }
}

void OutputFolder::Write(const std::string& relative, std::string_view bytes) { Put(relative, bytes, "wbx"); }

void OutputFolder::Append(const std::string& relative, std::string_view bytes) { Put(relative, bytes, "ab"); }

void OutputFolder::Put(const std::string& relative, std::string_view bytes, const char* mode) {
  const fs::path rel(relative);
  for (const auto& part : rel)
    if (part.empty() || part == "." || part == ".." || rel.is_absolute() || SafeFileName(part.string()) != part.string())
      throw InputError(fmt::format("{}: '{}' is not a safe file name inside the results folder", target_.string(), relative));
  const fs::path file = tmp_ / rel;
  // Folders below the temporary one at a time, never the temporary itself:
  // once an interrupt has removed it, a late write must fail, not bring it back.
  fs::path dir = tmp_;
  for (auto part = rel.begin(); std::next(part) != rel.end(); ++part) {
    dir /= *part;
    std::error_code ec;
    fs::create_directory(dir, ec);
    if (ec) Throw((target_ / rel).string(), "cannot create folder", ec.value());
  }
  std::FILE* f = std::fopen(file.c_str(), mode);
  if (!f) Throw((target_ / rel).string(), "cannot write file", errno);
  const bool ok = bytes.empty() || std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
  const int err = errno;
  const bool flushed = std::fflush(f) == 0;
  const int err2 = errno;
  std::fclose(f);
  if (!ok || !flushed) Throw((target_ / rel).string(), "write failed", ok ? err2 : err);
}

void OutputFolder::Commit(const std::string& marker_text) {
  // The marker names the kind of folder, so that only a writer of this kind
  // replaces it later.
  auto marker = nlohmann::ordered_json::parse(marker_text, nullptr, false);
  if (!marker.is_object()) marker = nlohmann::ordered_json::object();
  marker["kind"] = kind_;
  Write(kResultsMarker, marker.dump() + "\n");
  std::error_code ec;
  // Checked again: a folder may have appeared at the name, or been replaced,
  // while this output was written. --force covered only what was there.
  struct stat now {};
  const bool same = forced_ && ::lstat(target_.c_str(), &now) == 0 && now.st_dev == forced_->first && now.st_ino == forced_->second;
  if (const std::string why = Refusal(same); !why.empty()) {
    const fs::path kept = target_.parent_path() / fmt::format("{}.mubench-new-{}", Stem(target_.filename().string()), getpid());
    if (std::rename(tmp_.c_str(), kept.c_str()) == 0) {
      Unregister(tmp_);
      committed_ = true;
      Throw(target_.string(), fmt::format("changed while mubench was writing it and {}; the new output is in {}", why.substr(why.find(' ') + 1), kept.string()), 0);
    }
    Throw(target_.string(), fmt::format("changed while mubench was writing it and {}", why.substr(why.find(' ') + 1)), 0);
  }
  const bool exists = fs::exists(fs::symlink_status(target_, ec));
  if (!exists) {
    if (std::rename(tmp_.c_str(), target_.c_str()) != 0) Throw(target_.string(), "cannot move the results into place", errno);
  } else if (!std::getenv("MUBENCH_TEST_NO_EXCHANGE") &&  // tests only: the fallback of NFS and CIFS
             renameat2(AT_FDCWD, tmp_.c_str(), AT_FDCWD, target_.c_str(), RENAME_EXCHANGE) == 0) {
    // Swapped atomically: the temporary's name now holds the old results.
    fs::remove_all(tmp_, ec);
  } else {
    // No RENAME_EXCHANGE on this file system: the old results aside, the new
    // ones in, and only then the old ones removed.
    const fs::path old = Temporary(target_.parent_path(), target_.filename().string(), "old");
    {
      std::lock_guard<std::mutex> lock(RegistryMutex());
      Restores()[old.string()] = target_.string();  // a signal now puts them back
    }
    if (std::rename(target_.c_str(), old.c_str()) != 0) {
      const int err = errno;
      UnregisterRestore(old);
      Throw(target_.string(), "cannot move the old results aside", err);
    }
    // Tests only: hold here, between the two renames, for a signal to land.
    if (const char* pause = std::getenv("MUBENCH_TEST_PAUSE_BETWEEN_RENAMES_MS"))
      std::this_thread::sleep_for(std::chrono::milliseconds(std::atoi(pause)));
    if (std::rename(tmp_.c_str(), target_.c_str()) != 0) {
      const int err = errno;
      std::rename(old.c_str(), target_.c_str());
      UnregisterRestore(old);
      Throw(target_.string(), "cannot move the results into place", err);
    }
    fs::remove_all(old, ec);
    UnregisterRestore(old);
  }
  Unregister(tmp_);
  committed_ = true;
}

void InstallSignalCleanup() {
  static std::once_flag once;
  std::call_once(once, [] {
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGINT);
    sigaddset(&set, SIGTERM);
    sigaddset(&set, SIGHUP);
    pthread_sigmask(SIG_BLOCK, &set, nullptr);
    // A closed pipe is a write error (EPIPE), reported and cleaned up like a
    // full disk, not a signal that kills the process mid-write.
    std::signal(SIGPIPE, SIG_IGN);
    std::thread([set] {
      int sig = 0;
      if (sigwait(&set, &sig) != 0) return;
      {
        std::lock_guard<std::mutex> lock(RegistryMutex());
        std::error_code ec;
        // Old results set aside go back where they were, unless the new ones
        // are already in place; temporaries and locks are removed.
        for (const auto& [old, target] : Restores()) {
          if (!fs::exists(fs::symlink_status(target, ec)))
            fs::rename(old, target, ec);
          else
            fs::remove_all(old, ec);
        }
        for (const auto& p : Registry()) fs::remove_all(p, ec);
      }
      std::_Exit(128 + sig);
    }).detach();
  });
}

}  // namespace mubench
