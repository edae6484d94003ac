// Writes a whole file or nothing: the content goes to a temporary file beside
// the target, which is renamed over it only when everything was written.
// "-" names stdout; a character device, a FIFO, a socket, or any path under
// /dev/ or /proc/ (/dev/null, /dev/stdout, /dev/fd/3) is written in place,
// not replaced by a regular file; a symbolic link is followed (its target
// is replaced, not the link). New files get
// mode 0666 & ~umask, as any program that creates a file.
#ifndef ODOCAL_FILES_H_
#define ODOCAL_FILES_H_

#include <cstdint>
#include <cstdio>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace odocal {

// A streaming output file, all or nothing: Open, Append as often as needed,
// then Commit (or Abort; the destructor aborts an uncommitted file). For a
// regular file the content goes to "<path>.tmp.XXXXXX" and Commit renames it
// over 'path'; for "-", a character device or a FIFO it is written directly
// (Commit flushes). Every error is "<path>: cannot write: <reason>".
class AtomicFileWriter {
 public:
  AtomicFileWriter() = default;
  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;
  ~AtomicFileWriter();

  bool Open(const std::string& path, std::string* error);
  bool Append(std::string_view data, std::string* error);
  // Flushes, syncs and closes the temporary file without renaming it; then
  // Commit only renames. Lets several files be made ready before any target
  // changes (WriteFilesAtomically).
  bool Finish(std::string* error);
  bool Commit(std::string* error);
  // Removes the temporary file; the target is left as it was.
  void Abort();

  // True when the output is written in place ("-", a device, a FIFO).
  bool streams() const { return streams_; }
  const std::string& path() const { return path_; }
  // The temporary file ("" when streaming or not open).
  const std::string& temporary_path() const { return tmp_path_; }

 private:
  bool Fail(std::string* error);

  std::string path_;
  std::string tmp_path_;
  std::FILE* file_ = nullptr;
  // The stdio buffer of a temporary file: large, so that a batch's
  // JSON Lines go out in a few writes, not one per 4 KiB.
  std::unique_ptr<char[]> buffer_;
  bool streams_ = false;
  bool finished_ = false;
};

// True when 'path' is written in place: "-", a character device, a FIFO, a
// socket, or a path under /dev/ or /proc/.
bool IsStreamPath(const std::string& path);

// Returns false and fills 'error' (may be null; "<path>: <reason>") when the
// file cannot be written; the target is then left as it was.
bool WriteFileAtomically(const std::string& path,
                         const std::string& content,
                         std::string* error);

// Writes several files all or nothing: every content goes to a temporary
// file first; only when all are written are they renamed over their targets.
// When a rename fails, the targets already renamed are restored (an existing
// one from a hard link made before, a new one removed), so no target has
// changed. Stream targets ("-", devices, FIFOs) are written after the files.
struct FileContent {
  std::string path;
  std::string content;
};
bool WriteFilesAtomically(const std::vector<FileContent>& files,
                          std::string* error);

// Reading a file named by the user (a dataset's files, a bag, metadata.yaml,
// an import config, a calibration, a batch manifest): the one way odocal
// opens one. The open is non-blocking (a FIFO without a writer does not
// block it), then fstat on the descriptor refuses anything but a regular
// file (a FIFO, a device such as /dev/zero, a socket; a directory unless
// 'directory_allowed') and a file larger than 'max_bytes', before a byte is
// read. Errors, one line each: "<path>: cannot open file: no such file",
// "<path>: cannot open file: Permission denied (the file exists but is not
// readable)", "<path>: cannot open file: not a regular file (a FIFO)",
// "<path>: file too large (N bytes; the limit is 16 MiB)".
struct InputFile {
  // Close-on-exec; the caller's. Opened O_NONBLOCK, which stays set: it
  // does not change a read, pread, mmap or fdopen of a regular file or a
  // directory (it applies to FIFOs, sockets and devices, refused here). A
  // caller that hands 'fd' to code that could meet another kind of file
  // must clear it.
  int fd = -1;
  uint64_t size_bytes = 0;  // From fstat.
  bool is_directory = false;
};
bool OpenInputFile(const std::string& path,
                   uint64_t max_bytes,
                   bool directory_allowed,
                   InputFile* file,
                   std::string* error);
// OpenInputFile (no directory), then reads the whole file into '*content':
// also "<path>: file too large (more than 16 MiB)" when it grew past the
// limit while being read, "<path>: cannot read file: <reason>".
bool ReadInputFile(const std::string& path,
                   uint64_t max_bytes,
                   std::string* content,
                   std::string* error);
// "1 GiB", "16 MiB" or "N bytes" (whole GiB and MiB only).
std::string FormatByteSize(uint64_t bytes);

// The one sanitiser of text from files, used by every printer (the text
// table, bag-info, the SVG report, the ROS 2 parameter file, and the error
// lines of the odocal binary): names, topics, joints, storage ids and
// definitions come from user files and may hold any bytes.
// 'text' (a dataset name, a run id, a topic, a message quoting them) as one
// printable line: each invalid UTF-8 sequence becomes U+FFFD, and every control
// character becomes visible text that a terminal does not act on: C0
// (U+0000-U+001F: ESC, CR, LF, tab, ...) and DEL as "\x1b", C1
// (U+0080-U+009F, e.g. CSI U+009B and NEL U+0085) and the line and
// paragraph separators U+2028/U+2029 as "\u009b". So a name can neither
// move the cursor, recolour the terminal, nor start a new line (or a new
// YAML key: YAML 1.1 counts NEL, U+2028 and U+2029 as line breaks).
std::string PrintableText(const std::string& text);

// Temporaries (AtomicFileWriter's "<path>.tmp.XXXXXX", a dataset directory
// being written, a bag reader's decompressed copies) are registered while
// they exist, so that a command stopped by a signal can remove them
// (apps/stop_signals.h). CreateTemporary runs 'create' (which makes the file
// or directory 'path' and returns true) under the registry's lock and
// registers 'path' (as it reads after 'create': a mkdtemp pattern is
// registered with its final name) when it succeeds; once RemoveTemporaries has
// run it never returns (the process is exiting). ForgetTemporary drops a path
// that was renamed into place or removed.
bool CreateTemporary(const std::string& path,
                     const std::function<bool()>& create);
void ForgetTemporary(const std::string& path);
// Removes every registered temporary (recursively for a directory) and
// blocks every later CreateTemporary. Returns with the lock held: call it
// only right before the process exits (_exit).
void RemoveTemporaries();

// Formats a double with the fewest significant digits that read back to the
// same value (std::to_chars), in printf %g layout with at least 15 digits of
// precision: 0.385 -> "0.385", 10000 -> "10000", 1e-7 -> "1e-07", 4 -> "4".
std::string FormatDouble(double value);

}  // namespace odocal

#endif  // ODOCAL_FILES_H_
