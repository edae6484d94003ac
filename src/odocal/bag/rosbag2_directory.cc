#include "odocal/bag/rosbag2_directory.h"

#include <stdlib.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <limits>
#include <map>
#include <set>
#include <system_error>
#include <utility>
#include <vector>

#include "odocal/bag/bag_limits.h"
#include "odocal/bag/decompress.h"
#include "odocal/bag/mcap_reader.h"
#include "odocal/bag/sqlite_reader.h"
#include "odocal/files.h"
#include "odocal/util/fail.h"
#include "odocal/util/paths.h"
#include "yaml-cpp/yaml.h"

namespace odocal::bag {
namespace {

namespace fs = std::filesystem;
using internal::Fail;

struct Metadata {
  std::string storage;  // "sqlite3" or "mcap".
  std::vector<fs::path> files;
  bool zstd_files = false;
  bool zstd_messages = false;
};

std::string Lower(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(), [](unsigned char c) {
    return std::tolower(c);
  });
  return text;
}

std::string Scalar(const YAML::Node& node, const char* key) {
  const YAML::Node value = node[key];
  return value && value.IsScalar() ? value.as<std::string>() : std::string();
}

// metadata.yaml is small (a few KiB; one line per topic): more is no
// metadata.
constexpr uint64_t kMaxMetadataBytes = uint64_t{16} << 20;

bool ParseMetadataYaml(const fs::path& yaml_path,
                       const YAML::Node& root,
                       Metadata* metadata,
                       std::string* error);

// Reads metadata.yaml through util's open (a FIFO or a device is refused)
// and walks it; any YAML exception, at load or in the walk, is bad input
// with its line.
bool ParseMetadata(const fs::path& yaml_path,
                   Metadata* metadata,
                   std::string* error) {
  const std::string name = yaml_path.string();
  std::string text;
  if (!ReadInputFile(name, kMaxMetadataBytes, &text, error)) return false;
  try {
    return ParseMetadataYaml(yaml_path, YAML::Load(text), metadata, error);
  } catch (const YAML::Exception& e) {
    const std::string where =
        e.mark.is_null() ? "" : ": line " + std::to_string(e.mark.line + 1);
    return Fail(error, name + where + ": " + e.msg);
  }
}

bool ParseMetadataYaml(const fs::path& yaml_path,
                       const YAML::Node& root,
                       Metadata* metadata,
                       std::string* error) {
  const std::string name = yaml_path.string();
  const YAML::Node info =
      root.IsMap() ? root["rosbag2_bagfile_information"] : YAML::Node();
  if (!info || !info.IsMap()) {
    return Fail(error, name + ": no 'rosbag2_bagfile_information' map");
  }
  metadata->storage = Scalar(info, "storage_identifier");
  if (metadata->storage != "sqlite3" && metadata->storage != "mcap") {
    return Fail(error,
                name + ": storage_identifier '" + metadata->storage +
                    "' (supported: sqlite3, mcap)");
  }
  const YAML::Node paths = info["relative_file_paths"];
  if (!paths || !paths.IsSequence() || paths.size() == 0) {
    return Fail(error, name + ": no relative_file_paths");
  }
  // The path guard of the dataset loader (util/paths.h): a listed file
  // must lie inside the recording's directory, and be listed once.
  const std::string dir = yaml_path.parent_path().string();
  std::set<std::string> seen;
  for (size_t i = 0; i < paths.size(); ++i) {
    const YAML::Node path = paths[i];
    const std::string key = "relative_file_paths[" + std::to_string(i) + "]";
    if (!path.IsScalar()) {
      return Fail(error, name + ": " + key + ": expected a file name");
    }
    const std::string listed = path.as<std::string>();
    const internal::NamedFile file =
        internal::ResolveNamedFile(dir.empty() ? "." : dir, listed);
    if (!file.inside) {
      return Fail(error,
                  name + ": " + key + ": '" + listed +
                      "' leads outside the recording's directory (" +
                      file.escape + ")");
    }
    if (!seen.insert(file.canonical).second) {
      return Fail(error,
                  name + ": " + key + ": '" + listed +
                      "' is listed twice (its messages would count twice)");
    }
    metadata->files.push_back(file.path);
  }
  const std::string format = Lower(Scalar(info, "compression_format"));
  const std::string mode = Lower(Scalar(info, "compression_mode"));
  if (!format.empty() && format != "zstd") {
    return Fail(
        error,
        name + ": compression_format '" + format + "' (supported: zstd)");
  }
  if (format == "zstd") {
    if (mode != "file" && mode != "message") {
      return Fail(error,
                  name + ": compression_mode '" + mode +
                      "' (expected file or message)");
    }
    metadata->zstd_files = mode == "file";
    metadata->zstd_messages = mode == "message";
  }
  if (metadata->zstd_messages && metadata->storage == "mcap") {
    return Fail(error,
                name +
                    ": compression_mode message with mcap storage "
                    "(rosbag2 compresses MCAP in its chunks)");
  }
  return true;
}

// Several storage files read as one bag.
class MultiFileReader : public BagReader {
 public:
  MultiFileReader(BagFormat format, fs::path temporary_directory)
      : format_(format), temporary_directory_(std::move(temporary_directory)) {}
  ~MultiFileReader() override {
    readers_.clear();  // Closes the files before their directory goes.
    if (!temporary_directory_.empty()) {
      std::error_code ignored;
      fs::remove_all(temporary_directory_, ignored);
      ForgetTemporary(temporary_directory_.string());
    }
  }

  // Topics of the same name and type are one connection: found by a map,
  // so adding a file of T topics costs O(T log T), not O(T^2).
  void Add(std::unique_ptr<BagReader> reader, const std::string& name) {
    std::map<int, int> to_global;
    for (const Connection& connection : reader->connections()) {
      const auto [known, added] =
          by_name_.emplace(std::make_pair(connection.topic, connection.type),
                           static_cast<int>(connections_.size()));
      if (added) {
        connections_.push_back(connection);
        connections_.back().id = known->second;
      }
      to_global[connection.id] = known->second;
    }
    readers_.push_back(std::move(reader));
    to_global_.push_back(std::move(to_global));
    file_names_.push_back(name);
  }

  BagFormat format() const override { return format_; }
  const std::vector<Connection>& connections() const override {
    return connections_;
  }
  bool ReadMessages(const std::function<bool(const Message&)>& visit,
                    std::string* error) override {
    bool stopped = false;
    for (size_t i = 0; i < readers_.size() && !stopped; ++i) {
      const std::map<int, int>& to_global = to_global_[i];
      std::string unknown;
      const bool ok = readers_[i]->ReadMessages(
          [&](const Message& message) {
            const auto global = to_global.find(message.connection_id);
            if (global == to_global.end()) {
              unknown = "a message on topic id " +
                        std::to_string(message.connection_id) +
                        ", which the file does not define";
              return false;
            }
            Message remapped = message;
            remapped.connection_id = global->second;
            stopped = !visit(remapped);
            return !stopped;
          },
          error);
      if (!ok) return false;
      if (!unknown.empty()) {
        return Fail(error, file_names_[i] + ": " + unknown);
      }
    }
    return true;
  }

 private:
  BagFormat format_;
  fs::path temporary_directory_;
  std::vector<std::unique_ptr<BagReader>> readers_;
  std::vector<std::map<int, int>> to_global_;
  std::vector<Connection> connections_;
  std::map<std::pair<std::string, std::string>, int> by_name_;
  std::vector<std::string> file_names_;
};

// A new directory under the system's temporary directory.
bool MakeTemporaryDirectory(fs::path* directory, std::string* error) {
  std::error_code code;
  std::string pattern =
      (fs::temp_directory_path(code) / "odocal-bag-XXXXXX").string();
  // Registered (odocal/files.h) so that a stop signal removes it.
  if (code || !CreateTemporary(pattern, [&pattern]() {
        return mkdtemp(pattern.data()) != nullptr;
      })) {
    return Fail(error, "cannot create a temporary directory in " + pattern);
  }
  *directory = pattern;
  return true;
}

// Opens one storage file of a rosbag2 directory (decompressing it first
// into 'temporary_directory' when compression_mode is file).
// into 'temporary_directory' when compression_mode is file, under a name
// that starts with its position 'index' in the list: two files of one base
// name in different folders stay two files).
std::unique_ptr<BagReader> OpenStorageFile(const Metadata& metadata,
                                           const fs::path& path,
                                           size_t index,
                                           const fs::path& temporary_directory,
                                           std::string* error) {
  InputFile file;
  if (!OpenInputFile(path.string(),
                     std::numeric_limits<uint64_t>::max(),
                     /*directory_allowed=*/false,
                     &file,
                     error)) {
    if (error != nullptr) *error += " (listed in metadata.yaml)";
    return nullptr;
  }
  ::close(file.fd);
  fs::path storage = path;
  if (metadata.zstd_files) {
    storage =
        temporary_directory / (std::to_string(index) + "-" +
                               path.filename().replace_extension("").string());
    std::string codec_error;
    if (!DecompressZstdFile(
            path, storage, file.size_bytes * kMaxFileExpansion, &codec_error)) {
      Fail(error, path.string() + ": " + codec_error);
      return nullptr;
    }
  }
  if (metadata.storage == "mcap") return McapReader::Open(storage, error);
  return SqliteReader::Open(
      storage, path.string(), metadata.zstd_messages, error);
}

bool ListStorageFiles(const fs::path& directory,
                      Metadata* metadata,
                      std::string* error) {
  std::error_code code;
  for (const fs::directory_entry& entry :
       fs::directory_iterator(directory, code)) {
    const std::string extension = entry.path().extension().string();
    if (extension == ".db3" || extension == ".mcap") {
      metadata->files.push_back(entry.path());
      const std::string storage = extension == ".db3" ? "sqlite3" : "mcap";
      if (!metadata->storage.empty() && metadata->storage != storage) {
        return Fail(error,
                    directory.string() +
                        ": both .db3 and .mcap files and no "
                        "metadata.yaml");
      }
      metadata->storage = storage;
    }
  }
  if (code || metadata->files.empty()) {
    return Fail(error,
                directory.string() +
                    ": not a rosbag2 directory (no metadata.yaml, no "
                    ".db3 or .mcap files)");
  }
  std::sort(metadata->files.begin(), metadata->files.end());
  return true;
}

}  // namespace

std::unique_ptr<BagReader> OpenRosbag2Directory(const fs::path& directory,
                                                std::string* error) {
  Metadata metadata;
  const fs::path yaml = directory / "metadata.yaml";
  std::error_code code;
  const bool ok = fs::exists(yaml, code)
                      ? ParseMetadata(yaml, &metadata, error)
                      : ListStorageFiles(directory, &metadata, error);
  if (!ok) return nullptr;
  fs::path temporary;
  if (metadata.zstd_files && !MakeTemporaryDirectory(&temporary, error)) {
    return nullptr;
  }
  auto reader = std::make_unique<MultiFileReader>(
      metadata.storage == "mcap" ? BagFormat::kMcap : BagFormat::kRos2Sqlite,
      temporary);
  for (size_t i = 0; i < metadata.files.size(); ++i) {
    const fs::path& file = metadata.files[i];
    std::unique_ptr<BagReader> part =
        OpenStorageFile(metadata, file, i, temporary, error);
    if (part == nullptr) return nullptr;
    reader->Add(std::move(part), file.string());
  }
  return reader;
}

std::unique_ptr<BagReader> OpenDb3File(const fs::path& path,
                                       std::string* error) {
  Metadata metadata;
  metadata.storage = "sqlite3";
  const fs::path yaml = path.parent_path() / "metadata.yaml";
  std::error_code code;
  if (fs::exists(yaml, code)) {
    Metadata listed;
    if (!ParseMetadata(yaml, &listed, error)) return nullptr;
    metadata.zstd_messages = listed.zstd_messages;
  }
  return SqliteReader::Open(path, path.string(), metadata.zstd_messages, error);
}

}  // namespace odocal::bag
