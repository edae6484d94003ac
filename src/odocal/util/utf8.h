// The one UTF-8 decoder of odocal, for the writers that must not pass text
// through unchecked (the SVG writer, the text table, the ROS 2 parameter
// file's comment): names and run ids come from user files and may hold any
// bytes.
#ifndef ODOCAL_UTIL_UTF8_H_
#define ODOCAL_UTIL_UTF8_H_

#include <cstddef>
#include <string>
#include <string_view>

namespace odocal::internal {

// U+FFFD REPLACEMENT CHARACTER, what an invalid sequence becomes.
constexpr char32_t kReplacementCharacter = 0xFFFD;

// Decodes the code point at text[*pos] into '*code_point' and advances
// '*pos' past it. Returns false (and sets U+FFFD) for an ill-formed
// sequence, then skips its maximal subpart (Unicode 15, section 3.9: each
// maximal subpart becomes one U+FFFD): a stray continuation byte, a lead
// byte not followed by enough continuation bytes, an overlong form, a
// surrogate (U+D800-U+DFFF) or a value above U+10FFFF. Precondition:
// *pos < text.size().
inline bool DecodeUtf8(std::string_view text,
                       size_t* pos,
                       char32_t* code_point) {
  const auto byte = [&](size_t i) {
    return static_cast<unsigned char>(text[i]);
  };
  const unsigned char lead = byte(*pos);
  ++*pos;
  *code_point = kReplacementCharacter;
  if (lead < 0x80) {
    *code_point = lead;
    return true;
  }
  int length = 0;
  char32_t value = 0;
  // The allowed range of the second byte excludes overlong forms,
  // surrogates and values above U+10FFFF (Table 3-7).
  unsigned char second_min = 0x80, second_max = 0xBF;
  if (lead >= 0xC2 && lead <= 0xDF) {
    length = 2;
    value = lead & 0x1F;
  } else if (lead >= 0xE0 && lead <= 0xEF) {
    length = 3;
    value = lead & 0x0F;
    if (lead == 0xE0) second_min = 0xA0;
    if (lead == 0xED) second_max = 0x9F;
  } else if (lead >= 0xF0 && lead <= 0xF4) {
    length = 4;
    value = lead & 0x07;
    if (lead == 0xF0) second_min = 0x90;
    if (lead == 0xF4) second_max = 0x8F;
  } else {
    return false;  // 0x80-0xC1 or 0xF5-0xFF: never a lead byte.
  }
  for (int k = 1; k < length; ++k) {
    if (*pos >= text.size()) return false;
    const unsigned char next = byte(*pos);
    const unsigned char min = k == 1 ? second_min : 0x80;
    const unsigned char max = k == 1 ? second_max : 0xBF;
    if (next < min || next > max) return false;  // 'next' starts anew.
    value = (value << 6) | (next & 0x3F);
    ++*pos;
  }
  *code_point = value;
  return true;
}

// Appends 'code_point' (at most U+10FFFF, not a surrogate) as UTF-8.
inline void AppendUtf8(char32_t code_point, std::string* out) {
  if (code_point < 0x80) {
    out->push_back(static_cast<char>(code_point));
  } else if (code_point < 0x800) {
    out->push_back(static_cast<char>(0xC0 | (code_point >> 6)));
    out->push_back(static_cast<char>(0x80 | (code_point & 0x3F)));
  } else if (code_point < 0x10000) {
    out->push_back(static_cast<char>(0xE0 | (code_point >> 12)));
    out->push_back(static_cast<char>(0x80 | ((code_point >> 6) & 0x3F)));
    out->push_back(static_cast<char>(0x80 | (code_point & 0x3F)));
  } else {
    out->push_back(static_cast<char>(0xF0 | (code_point >> 18)));
    out->push_back(static_cast<char>(0x80 | ((code_point >> 12) & 0x3F)));
    out->push_back(static_cast<char>(0x80 | ((code_point >> 6) & 0x3F)));
    out->push_back(static_cast<char>(0x80 | (code_point & 0x3F)));
  }
}

}  // namespace odocal::internal

#endif  // ODOCAL_UTIL_UTF8_H_
