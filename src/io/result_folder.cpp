#include "io/result_folder.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <system_error>

#include <fmt/format.h>

#include "core/error.hpp"

namespace pg::io {

namespace fs = std::filesystem;

namespace {

// The target without a trailing separator ("out/" names the folder "out").
fs::path normalised(fs::path p) {
  p = p.lexically_normal();
  if (p.filename().empty() && p.has_parent_path()) p = p.parent_path();
  return p;
}

fs::path parent_of(const fs::path& p) {
  return p.has_parent_path() ? p.parent_path() : fs::path(".");
}

std::string megabytes(std::uintmax_t bytes) {
  return fmt::format("{:.1f} MB", static_cast<double>(bytes) / 1e6);
}

// The pid written in a lock file by its holder ("" if unreadable).
std::string holder_of(int fd) {
  char buf[32] = {};
  const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
  if (n <= 0) return "";
  std::string s(buf, static_cast<std::size_t>(n));
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}

void sync_folder(const fs::path& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd >= 0) {
    (void)::fsync(fd);
    ::close(fd);
  }
}

// The target, normalised, with its parent folder made (results/ on a first run).
fs::path prepared_target(fs::path target, const std::string& key) {
  target = normalised(std::move(target));
  const fs::path name = target.filename();
  if (name.empty() || name == "." || name == "..") {
    throw InputError(fmt::format("{}: \"{}\" does not name a folder; give the result folder a name",
                                 key, target.string()));
  }
  std::error_code ec;
  fs::create_directories(parent_of(target), ec);
  if (ec) {
    throw InputError(fmt::format("{}: cannot create the folder \"{}\": {}", key,
                                 parent_of(target).string(), ec.message()));
  }
  return target;
}

}  // namespace

std::string system_reason(int error_number) { return std::strerror(error_number); }

std::uintmax_t space_needed(std::uintmax_t bytes) { return bytes + bytes / 2 + (1u << 20); }

void check_free_space(const fs::path& dir, std::uintmax_t bytes, const std::string& key) {
  struct statvfs vfs {};
  if (::statvfs(dir.c_str(), &vfs) != 0) return;  // nothing to say: the writes will tell
  if ((vfs.f_flag & ST_RDONLY) != 0) {
    throw InputError(
        fmt::format("{}: cannot write into \"{}\": {}", key, dir.string(), system_reason(EROFS)));
  }
  const std::uintmax_t free_bytes =
      static_cast<std::uintmax_t>(vfs.f_bavail) * static_cast<std::uintmax_t>(vfs.f_frsize);
  const std::uintmax_t need = space_needed(bytes);
  if (bytes > 0 && free_bytes < need) {
    throw InputError(fmt::format(
        "{}: \"{}\" has {} free, but the results need about {} (estimated from the mesh, the "
        "sample interval and the snapshots); free some space or choose another place",
        key, dir.string(), megabytes(free_bytes), megabytes(need)));
  }
}

FolderLock::FolderLock(const fs::path& target, const std::string& key) {
  const fs::path t = prepared_target(target, key);
  file_ = parent_of(t) / ("." + t.filename().string() + ".lock");
  // The holder removes its lock file when done, so a file locked here may have been
  // unlinked meanwhile: lock, then check that the path still names the locked file.
  for (int attempt = 0; attempt < 8; ++attempt) {
    fd_ = ::open(file_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
    if (fd_ < 0) {
      const int e = errno;
      throw InputError(fmt::format("{}: cannot create the lock file \"{}\": {}", key,
                                   file_.string(), system_reason(e)));
    }
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      const int e = errno;
      const std::string pid = holder_of(fd_);
      ::close(fd_);
      fd_ = -1;
      if (e == EWOULDBLOCK) {
        throw InputError(fmt::format(
            "{}: \"{}\" is being written by another pistongap process{} (lock \"{}\"); wait "
            "for it to finish, or choose another folder",
            key, t.string(), pid.empty() ? "" : " (pid " + pid + ")", file_.string()));
      }
      throw InputError(
          fmt::format("{}: cannot lock \"{}\": {}", key, file_.string(), system_reason(e)));
    }
    struct stat held {};
    struct stat named {};
    if (::fstat(fd_, &held) == 0 && ::stat(file_.c_str(), &named) == 0 &&
        held.st_ino == named.st_ino && held.st_dev == named.st_dev) {
      const std::string pid = fmt::format("{}\n", ::getpid());
      if (::ftruncate(fd_, 0) == 0) (void)::pwrite(fd_, pid.data(), pid.size(), 0);
      return;
    }
    ::close(fd_);
    fd_ = -1;
  }
  throw InputError(
      fmt::format("{}: cannot lock \"{}\": it keeps being replaced", key, file_.string()));
}

FolderLock::~FolderLock() {
  if (fd_ >= 0) {
    ::unlink(file_.c_str());  // while still locked: see the constructor
    ::close(fd_);
  }
}

ResultFolder::ResultFolder(fs::path target, ResultFolderOptions options)
    : target_(prepared_target(std::move(target), options.key)),
      options_(std::move(options)),
      lock_(target_, options_.key) {
  const std::string& key = options_.key;
  const fs::path parent = parent_of(target_);
  const std::string name = target_.filename().string();
  std::error_code ec;
  const auto st = fs::symlink_status(target_, ec);
  if (ec && st.type() != fs::file_type::not_found) {
    throw InputError(fmt::format("{}: cannot use \"{}\": {}", key, target_.string(), ec.message()));
  }
  if (st.type() == fs::file_type::directory) {
    const bool empty = fs::is_empty(target_, ec);
    if (ec) {
      throw InputError(
          fmt::format("{}: cannot read \"{}\": {}", key, target_.string(), ec.message()));
    }
    if (!empty) {
      const bool is_result = fs::exists(target_ / options_.marker, ec);
      if (!is_result) {
        throw InputError(fmt::format(
            "{}: \"{}\" is not empty and is not a pistongap result folder (no {}); choose a new "
            "or empty folder",
            key, target_.string(), options_.marker));
      }
      if (!options_.overwrite) {
        throw InputError(fmt::format(
            "{}: \"{}\" already holds a result; pass --overwrite to replace it whole, or "
            "choose another folder",
            key, target_.string()));
      }
    }
  } else if (st.type() == fs::file_type::symlink) {
    throw InputError(fmt::format("{}: \"{}\" is a symbolic link; give the folder itself", key,
                                 target_.string()));
  } else if (st.type() != fs::file_type::not_found) {
    throw InputError(fmt::format("{}: \"{}\" exists and is not a folder", key, target_.string()));
  }
  // Writable, and room for the results, before anything is computed.
  check_free_space(parent, options_.estimated_bytes, key);
  // Staging folders of writers killed before they finished: the lock is ours, so no live
  // writer owns them.
  const std::string stale_prefix = "." + name + ".partial-";
  for (fs::directory_iterator it(parent, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string n = it->path().filename().string();
    if (n.rfind(stale_prefix, 0) == 0) {
      std::error_code rm;
      fs::remove_all(it->path(), rm);
      notice_ = fmt::format("removed \"{}\", left by an earlier run that was killed",
                            it->path().string());
    }
  }
  staging_ = parent / fmt::format("{}{}", stale_prefix, ::getpid());
  if (::mkdir(staging_.c_str(), 0755) != 0) {
    const int e = errno;
    throw InputError(
        fmt::format("{}: cannot write into \"{}\": {}", key, parent.string(), system_reason(e)));
  }
}

ResultFolder::~ResultFolder() {
  if (!committed_ && !keep_staging_ && !staging_.empty()) {
    std::error_code ec;
    fs::remove_all(staging_, ec);
  }
}

void ResultFolder::clear_staging() {
  std::error_code ec;
  for (fs::directory_iterator it(staging_, ec), end; !ec && it != end; it.increment(ec)) {
    std::error_code rm;
    fs::remove_all(it->path(), rm);
  }
}

SolverError ResultFolder::move_failed(int error_number) const {
  return SolverError(fmt::format("cannot move the results into \"{}\": {}; they are in \"{}\"",
                                 target_.string(), system_reason(error_number), staging_.string()));
}

void ResultFolder::commit() {
  // If the rename fails the staging folder is kept, and named, with the results in it.
  keep_staging_ = true;
  sync_folder(staging_);
  std::error_code ec;
  const bool exists = fs::exists(fs::symlink_status(target_, ec));
  if (exists) {
    // One rename swaps the new folder in and the old one out; then the old one goes.
    if (::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, target_.c_str(), RENAME_EXCHANGE) != 0) {
      const int e = errno;
      if (e != EINVAL && e != ENOSYS) {
        throw move_failed(e);
      }
      // A file system without the exchange: move the old one aside first.
      const fs::path old = parent_of(target_) /
                           fmt::format(".{}.replaced-{}", target_.filename().string(), ::getpid());
      if (::rename(target_.c_str(), old.c_str()) != 0 ||
          ::rename(staging_.c_str(), target_.c_str()) != 0) {
        const int e2 = errno;
        throw move_failed(e2);
      }
      fs::remove_all(old, ec);
    } else {
      fs::remove_all(staging_, ec);  // now the old result
    }
  } else if (::rename(staging_.c_str(), target_.c_str()) != 0) {
    const int e = errno;
    throw move_failed(e);
  }
  committed_ = true;
  sync_folder(parent_of(target_));
}

}  // namespace pg::io
