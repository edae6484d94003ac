// CRC-32 (IEEE 802.3, reflected polynomial 0xEDB88320, the zlib and MCAP
// checksum), incremental.
//
// Units & frames: bytes.
#ifndef ODOCAL_BAG_CRC32_H_
#define ODOCAL_BAG_CRC32_H_

#include <cstddef>
#include <cstdint>

namespace odocal::bag {

// Continues 'crc' (0 to start) over 'size' bytes; the result of one call over
// everything equals that of consecutive calls over its pieces.
uint32_t Crc32(uint32_t crc, const uint8_t* data, size_t size);

}  // namespace odocal::bag

#endif  // ODOCAL_BAG_CRC32_H_
