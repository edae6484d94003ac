// The one path guard for files that a description in a directory names
// (dataset.yaml's run files, a rosbag2 metadata.yaml's relative_file_paths):
// a name is resolved against the directory, symbolic links and ".." are
// resolved, and the result must lie inside the directory. Shared by the
// dataset loader (io) and the bag readers (bag).
#ifndef ODOCAL_UTIL_PATHS_H_
#define ODOCAL_UTIL_PATHS_H_

#include <filesystem>
#include <string>
#include <system_error>

namespace odocal::internal {

// 'path' with symbolic links and ".." resolved as far as it exists.
inline std::filesystem::path Canonical(const std::filesystem::path& path) {
  std::error_code error;
  std::filesystem::path canonical =
      std::filesystem::weakly_canonical(path, error);
  if (error) {
    canonical = std::filesystem::absolute(path, error).lexically_normal();
  }
  return canonical;
}

// Canonical(path) for a path expected to exist (a directory being read):
// std::filesystem::canonical, which is what weakly_canonical returns for a
// path that exists, without the stat weakly_canonical makes first to see
// whether it does; Canonical when it fails (the path is not there).
inline std::filesystem::path CanonicalOfExisting(
    const std::filesystem::path& path) {
  std::error_code error;
  std::filesystem::path canonical = std::filesystem::canonical(path, error);
  return error ? Canonical(path) : canonical;
}

// Whether 'path' lies inside 'dir' (both canonical), 'dir' itself excluded.
inline bool IsInside(const std::filesystem::path& path,
                     const std::filesystem::path& dir) {
  const std::filesystem::path relative = path.lexically_relative(dir);
  return !relative.empty() && *relative.begin() != ".." && relative != ".";
}

// A file named in a description inside 'dir', resolved.
struct NamedFile {
  std::string path;       // As messages name it: <dir>/<name>, or absolute.
  std::string canonical;  // Symbolic links and ".." resolved: an identity.
  bool inside = true;     // Whether it lies inside 'dir'.
  // When outside: how it leads there ("an absolute path", "a symbolic
  // link", "\"..\"").
  std::string escape;
};

// Whether 'named' is a plain file name (one component, not "." or "..")
// and full = dir / named is no symbolic link (or does not exist), found
// with one lstat: then Canonical(full) is Canonical(dir) / named, which
// lies inside dir.
inline bool IsPlainNameInDir(const std::filesystem::path& full,
                             const std::filesystem::path& named) {
  namespace fs = std::filesystem;
  if (named.has_parent_path() || named.has_root_path() ||
      !named.has_filename() || named == "." || named == "..") {
    return false;
  }
  std::error_code error;
  const fs::file_status status = fs::symlink_status(full, error);
  return status.type() == fs::file_type::not_found ||
         (!error && status.type() != fs::file_type::symlink);
}

// Canonical(full) for full = dir / named, with 'canonical_dir' =
// Canonical(dir) made once per directory: a plain file name that is no
// symbolic link (IsPlainNameInDir) resolves to canonical_dir / named, found
// with one lstat instead of a stat and a readlink per component of 'full';
// anything else goes to Canonical(full).
inline std::filesystem::path CanonicalInDir(
    const std::filesystem::path& canonical_dir,
    const std::filesystem::path& full,
    const std::filesystem::path& named) {
  return IsPlainNameInDir(full, named) ? canonical_dir / named
                                       : Canonical(full);
}

// 'name' resolved in 'dir', whose Canonical(dir) is 'canonical_dir' (made
// once for the many files one description names).
inline NamedFile ResolveNamedFile(const std::string& dir,
                                  const std::filesystem::path& canonical_dir,
                                  const std::string& name) {
  namespace fs = std::filesystem;
  const fs::path named(name);
  const fs::path full = named.is_absolute() ? named : fs::path(dir) / named;
  NamedFile file;
  file.path = full.string();
  file.canonical = CanonicalInDir(canonical_dir, full, named).string();
  file.inside = IsInside(file.canonical, canonical_dir);
  if (!file.inside) {
    file.escape =
        named.is_absolute() ? "an absolute path"
        : IsInside(canonical_dir / named.lexically_normal(), canonical_dir)
            ? "a symbolic link"
            : "\"..\"";
  }
  return file;
}

inline NamedFile ResolveNamedFile(const std::string& dir,
                                  const std::string& name) {
  return ResolveNamedFile(dir, Canonical(dir), name);
}

}  // namespace odocal::internal

#endif  // ODOCAL_UTIL_PATHS_H_
