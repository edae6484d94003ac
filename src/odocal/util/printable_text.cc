#include <cstdio>
#include <string>

#include "odocal/files.h"
#include "odocal/util/utf8.h"

namespace odocal {

using internal::AppendUtf8;
using internal::DecodeUtf8;

std::string PrintableText(const std::string& text) {
  std::string out;
  size_t pos = 0;
  while (pos < text.size()) {
    char32_t c = 0;
    DecodeUtf8(text, &pos, &c);  // An invalid sequence becomes U+FFFD.
    char escape[8];
    if (c < 0x20 || c == 0x7F) {
      std::snprintf(escape, sizeof(escape), "\\x%02x", static_cast<int>(c));
      out += escape;
    } else if ((c >= 0x80 && c <= 0x9F) || c == 0x2028 || c == 0x2029) {
      std::snprintf(escape, sizeof(escape), "\\u%04x", static_cast<int>(c));
      out += escape;
    } else {
      AppendUtf8(c, &out);
    }
  }
  return out;
}

}  // namespace odocal
