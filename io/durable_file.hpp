#pragma once
// Writing files so that nothing is lost: room is checked before a write, and a file is replaced
// only by a complete, verified, fsynced copy (write new, verify, then rename). The rename is
// atomic, so a crash at any moment leaves the old file or the new one, never a mix.
#include <cstdint>
#include <stdexcept>
#include <string>

namespace rods {

// Not enough room for a write: the message says what needed how much and where.
struct NoSpace : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Free bytes of the file system holding `folder`, for unprivileged users (UINT64_MAX when it
// cannot be told). Quotas are not seen: on a quota-limited file system the writes themselves
// fail, and are checked.
std::uint64_t freeSpace(const std::string& folder);

// The largest size any one file of this process may reach (ulimit -f; UINT64_MAX: none).
std::uint64_t fileSizeLimit();

// Throws NoSpace ("no space left on device for WHAT: needs about N MB, FOLDER has M MB free")
// when fewer than `bytes` (plus a margin of 256 kB and 5 %) fit in `folder`.
void requireRoom(const std::string& folder, std::uint64_t bytes, const std::string& what);

// fsync of a file or a folder (its directory entries); throws std::runtime_error naming it.
void syncFile(const std::string& path);
void syncFolder(const std::string& folder);

// Replaces `target` by the finished file `fresh` (same folder): fsync fresh, rename, fsync the
// folder. Throws std::runtime_error (target untouched) when a step fails.
void replaceWith(const std::string& fresh, const std::string& target);

// Writes `text` to `path` through PATH.tmp and replaceWith; throws naming the file.
void writeFileAtomically(const std::string& path, const std::string& text);

// The folder holding `path` ("." for a bare file name).
std::string parentFolder(const std::string& path);

// "12.3 MB"
std::string megabytes(std::uint64_t bytes);

}  // namespace rods
