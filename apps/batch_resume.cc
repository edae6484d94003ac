#include "apps/batch_resume.h"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include "nlohmann/json.hpp"

namespace odocal::apps {
namespace {

// The input a line was computed from ("" when it is not a batch line).
std::string InputOf(const std::string& line) {
  const nlohmann::json json = nlohmann::json::parse(line, nullptr, false);
  if (!json.is_object()) return "";
  for (const char* key : {"input", "dataset"}) {
    if (key == std::string("dataset") && !json.contains("error")) break;
    const auto it = json.find(key);
    if (it != json.end() && it->is_string()) return it->get<std::string>();
  }
  return "";
}

}  // namespace

bool ReadResumableLines(const std::string& path,
                        const std::vector<std::string>& inputs,
                        std::vector<std::string>* kept,
                        std::string* error) {
  kept->clear();
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    if (errno == ENOENT) return true;
    *error = path + ": cannot read: " + std::strerror(errno);
    return false;
  }
  std::ostringstream content;
  content << in.rdbuf();
  const std::string text = content.str();
  size_t begin = 0;
  while (kept->size() < inputs.size()) {
    const size_t end = text.find('\n', begin);
    if (end == std::string::npos) break;  // Cut short: recomputed.
    std::string line = text.substr(begin, end - begin);
    if (InputOf(line) != inputs[kept->size()]) break;
    kept->push_back(std::move(line));
    begin = end + 1;
  }
  return true;
}

bool IsErrorLine(const std::string& line) {
  const nlohmann::json json = nlohmann::json::parse(line, nullptr, false);
  return json.is_object() && json.contains("error");
}

}  // namespace odocal::apps
