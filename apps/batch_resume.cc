#include "apps/batch_resume.h"

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "apps/bag_input.h"
#include "apps/common_flags.h"
#include "gflags/gflags.h"
#include "odocal/batch.h"

namespace odocal::apps {

std::string OptionsFingerprint() {
  std::vector<std::string> settings;
  std::vector<std::string> names = MethodFlagNames();
  names.push_back("allow_outside");
  for (const std::string& name : names) {
    if (name == "v") continue;  // Logging only.
    std::string value;
    gflags::GetCommandLineOption(name.c_str(), &value);
    settings.push_back(name + "=" + value);
  }
  if (!FLAGS_config.empty()) {
    std::ifstream in(FLAGS_config, std::ios::binary);
    std::ostringstream content;
    content << in.rdbuf();
    settings.push_back("config=" + content.str());
  }
  return ResumeOptionsFingerprint(settings);
}

}  // namespace odocal::apps
