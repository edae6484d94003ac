// Typed, validated reads of the fields of a parsed YAML document (yaml-cpp),
// each failure one line "<file>: <key path>: <what> (line N)". Used by the
// dataset.yaml parser (io/manifest_parser.h).
#ifndef ODOCAL_IO_YAML_FIELDS_H_
#define ODOCAL_IO_YAML_FIELDS_H_

#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include "yaml-cpp/yaml.h"

namespace odocal::internal {

class YamlFieldReader {
 public:
  // 'file' names the document in messages; 'error' receives the failure and
  // 'warnings' the non-fatal findings. Neither may be null.
  YamlFieldReader(std::string file,
                  std::string* error,
                  std::vector<std::string>* warnings);

  // Sets the error "<file>: <key>: <what> (line N)", N the line of 'node',
  // and returns false.
  bool Fail(const std::string& key,
            const std::string& what,
            const YAML::Node& node) const;

  // "path.key", or "key" at the top level (empty 'path').
  static std::string Join(const std::string& path, const std::string& key);

  // "a map", "a list", "nothing" or the quoted scalar, for messages.
  static std::string Describe(const YAML::Node& node);

  // Checks that 'map' is a map with scalar, unique keys out of 'allowed'.
  // Unknown keys are errors, or warnings when 'warn_unknown'; their message
  // lists 'allowed' in sorted order.
  bool CheckKeys(const YAML::Node& map,
                 const std::string& path,
                 std::initializer_list<std::string_view> allowed,
                 bool warn_unknown) const;

  // The field 'key' of 'map' (at 'path'). '*present' (if not null) is false
  // when the field is absent or null, which is an error only if 'required'.
  bool GetMap(const YAML::Node& map,
              const std::string& path,
              const std::string& key,
              bool required,
              YAML::Node* out,
              bool* present = nullptr) const;
  // A non-empty scalar.
  bool GetString(const YAML::Node& map,
                 const std::string& path,
                 const std::string& key,
                 bool required,
                 std::string* value,
                 bool* present = nullptr) const;
  // A finite number; 'positive' also requires > 0. Under "robot" (dataset.yaml
  // and the import config alike) the wheel diameters, wheelbase_m and
  // counts_per_rev must also lie in their physical range
  // (RobotFieldProblem, types.h): a denormal wheelbase is refused here.
  bool GetNumber(const YAML::Node& map,
                 const std::string& path,
                 const std::string& key,
                 bool required,
                 bool positive,
                 double* value,
                 bool* present = nullptr) const;

  const std::string& file() const { return file_; }

 private:
  static bool IsGiven(const YAML::Node& node, bool* present);

  const std::string file_;
  std::string* const error_;
  std::vector<std::string>* const warnings_;
};

}  // namespace odocal::internal

#endif  // ODOCAL_IO_YAML_FIELDS_H_
