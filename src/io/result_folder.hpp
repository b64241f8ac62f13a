// Result folders that are either complete and consistent or marked as not
// (docs/user-guide.md, "The result-folder contract").
//
// A writer takes an exclusive advisory lock beside the target (".<name>.lock", flock), so a
// second writer is refused at once; writes everything into a fresh staging folder beside the
// target (".<name>.partial-<pid>"); and renames the staging folder into place only at the
// end, swapping it with an older result in one rename (RENAME_EXCHANGE) when --overwrite
// allows that. A process killed outright leaves the target as it was and a staging folder
// that the next writer removes.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

#include "core/error.hpp"

namespace pg::io {

/// An exclusive advisory lock (flock) on "<parent>/.<name>.lock" for a target folder.
/// Released (and its file removed) by the destructor; a killed process's lock ends with it.
class FolderLock {
 public:
  /// Throws pg::InputError naming `key` when another process holds the lock, or when the
  /// lock file cannot be created (with the system's reason).
  FolderLock(const std::filesystem::path& target, const std::string& key);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

  const std::filesystem::path& file() const { return file_; }

 private:
  std::filesystem::path file_;
  int fd_ = -1;
};

struct ResultFolderOptions {
  std::string key = "--out";  // named in messages
  bool overwrite = false;     // replace an existing result folder whole
  // Files that mark a folder as a pistongap result (summary.json, results.json): only such a
  // folder may be replaced with overwrite.
  std::string marker = "summary.json";
  std::uintmax_t estimated_bytes = 0;  // what the results will take; checked against free space
};

/// The file-system space needed for `bytes` of results: the margin covers file-system blocks
/// and an estimate's error.
std::uintmax_t space_needed(std::uintmax_t bytes);

class ResultFolder {
 public:
  /// Checks the target before anything is computed: it must be a new or empty folder, or a
  /// result folder with overwrite; its parent must be writable and have the space. Locks it,
  /// removes the staging folders of killed earlier writers and creates this one's. Throws
  /// pg::InputError naming options.key and the reason.
  ResultFolder(std::filesystem::path target, ResultFolderOptions options);
  /// An uncommitted staging folder is removed.
  ~ResultFolder();
  ResultFolder(const ResultFolder&) = delete;
  ResultFolder& operator=(const ResultFolder&) = delete;

  /// Where the results are written until commit().
  const std::filesystem::path& staging() const { return staging_; }
  const std::filesystem::path& target() const { return target_; }
  /// A staging folder of a killed earlier writer was removed (the message says so).
  const std::string& notice() const { return notice_; }

  /// Puts the staging folder in place of the target in one rename (the old result, if any,
  /// is then removed). Throws pg::SolverError with the system's reason.
  void commit();
  /// Empties the staging folder (after a failed write, to make room for a failure record).
  void clear_staging();
  bool committed() const { return committed_; }

 private:
  // The error of a rename that failed with `error_number` (the results stay in staging).
  SolverError move_failed(int error_number) const;

  std::filesystem::path target_;
  std::filesystem::path staging_;
  ResultFolderOptions options_;
  FolderLock lock_;
  std::string notice_;
  bool committed_ = false;
  bool keep_staging_ = false;  // a commit failed: the results stay where they are
};

/// Checks that results of about `bytes` fit on the file system of `dir` (an existing
/// folder) and that it is writable: pg::InputError naming `key` and the free space
/// otherwise. Used by ResultFolder and, for all its cases at once, by a sweep.
void check_free_space(const std::filesystem::path& dir, std::uintmax_t bytes,
                      const std::string& key);

/// The file-system reason of an error code, or of errno, in a sentence fragment.
std::string system_reason(int error_number);

}  // namespace pg::io
