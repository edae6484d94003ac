// A bounds-checked little-endian cursor over bytes held in memory: every
// read checks the bytes left first, so a length field can never send it
// past the end.
//
// Units & frames: bytes.
#ifndef ODOCAL_BAG_BYTE_CURSOR_H_
#define ODOCAL_BAG_BYTE_CURSOR_H_

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

namespace odocal::bag {

class ByteCursor {
 public:
  ByteCursor(const uint8_t* data, size_t size) : data_(data), size_(size) {}

  size_t offset() const { return offset_; }
  size_t remaining() const { return size_ - offset_; }
  const uint8_t* here() const { return data_ + offset_; }

  bool Skip(uint64_t n) {
    if (n > remaining()) return false;
    offset_ += static_cast<size_t>(n);
    return true;
  }
  bool ReadU8(uint8_t* v) { return ReadLe(v); }
  bool ReadU16(uint16_t* v) { return ReadLe(v); }
  bool ReadU32(uint32_t* v) { return ReadLe(v); }
  bool ReadU64(uint64_t* v) { return ReadLe(v); }
  // 'n' bytes in place.
  bool ReadBytes(uint64_t n, const uint8_t** bytes) {
    if (n > remaining()) return false;
    *bytes = here();
    offset_ += static_cast<size_t>(n);
    return true;
  }
  // A string or byte array with a u32 (MCAP, ROS 1) length prefix.
  bool ReadPrefixed32(std::string_view* text) {
    uint32_t n = 0;
    const uint8_t* bytes = nullptr;
    if (!ReadU32(&n) || !ReadBytes(n, &bytes)) return false;
    *text = std::string_view(reinterpret_cast<const char*>(bytes), n);
    return true;
  }
  bool ReadPrefixed32(std::string* text) {
    std::string_view view;
    if (!ReadPrefixed32(&view)) return false;
    text->assign(view);
    return true;
  }

 private:
  template <typename T>
  bool ReadLe(T* v) {
    if (sizeof(T) > remaining()) return false;
    T value = 0;
    for (size_t i = 0; i < sizeof(T); ++i) {
      value |= static_cast<T>(static_cast<T>(data_[offset_ + i]) << (8 * i));
    }
    *v = value;
    offset_ += sizeof(T);
    return true;
  }

  const uint8_t* data_;
  size_t size_;
  size_t offset_ = 0;
};

}  // namespace odocal::bag

#endif  // ODOCAL_BAG_BYTE_CURSOR_H_
