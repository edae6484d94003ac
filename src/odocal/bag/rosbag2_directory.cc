#include "odocal/bag/rosbag2_directory.h"

#include <stdlib.h>

#include <algorithm>
#include <cctype>
#include <map>
#include <system_error>
#include <utility>
#include <vector>

#include "odocal/bag/bag_limits.h"
#include "odocal/bag/decompress.h"
#include "odocal/bag/mcap_reader.h"
#include "odocal/bag/sqlite_reader.h"
#include "odocal/files.h"
#include "odocal/util/fail.h"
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

bool ParseMetadata(const fs::path& yaml_path,
                   Metadata* metadata,
                   std::string* error) {
  const std::string name = yaml_path.string();
  YAML::Node root;
  try {
    root = YAML::LoadFile(name);
  } catch (const YAML::Exception& e) {
    return Fail(
        error,
        name + ": line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  const YAML::Node info = root["rosbag2_bagfile_information"];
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
  for (const YAML::Node& path : paths) {
    if (!path.IsScalar())
      return Fail(error, name + ": bad relative_file_paths");
    metadata->files.push_back(yaml_path.parent_path() / path.as<std::string>());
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

  void Add(std::unique_ptr<BagReader> reader, const std::string& name) {
    std::map<int, int> to_global;
    for (const Connection& connection : reader->connections()) {
      int global = -1;
      for (const Connection& known : connections_) {
        if (known.topic == connection.topic && known.type == connection.type) {
          global = known.id;
        }
      }
      if (global < 0) {
        global = static_cast<int>(connections_.size());
        connections_.push_back(connection);
        connections_.back().id = global;
      }
      to_global[connection.id] = global;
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
std::unique_ptr<BagReader> OpenStorageFile(const Metadata& metadata,
                                           const fs::path& path,
                                           const fs::path& temporary_directory,
                                           std::string* error) {
  std::error_code code;
  if (!fs::is_regular_file(path, code)) {
    Fail(error, path.string() + ": listed in metadata.yaml but missing");
    return nullptr;
  }
  fs::path storage = path;
  if (metadata.zstd_files) {
    storage = temporary_directory / path.filename().replace_extension("");
    const uint64_t compressed = fs::file_size(path, code);
    std::string codec_error;
    if (!DecompressZstdFile(
            path, storage, compressed * kMaxFileExpansion, &codec_error)) {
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
  for (const fs::path& file : metadata.files) {
    std::unique_ptr<BagReader> part =
        OpenStorageFile(metadata, file, temporary, error);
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
