/* CRC-32 (IEEE, reflected polynomial 0xEDB88320, as zlib), 4 bits a step:
 * a 64-byte const table instead of 1 KiB keeps flash use small on targets
 * where the table check runs once per load. */
#include "boomtab.h"

static const uint32_t crc_nibble[16] = {0x00000000u, 0x1DB71064u, 0x3B6E20C8u, 0x26D930ACu,
                                        0x76DC4190u, 0x6B6B51F4u, 0x4DB26158u, 0x5005713Cu,
                                        0xEDB88320u, 0xF00F9344u, 0xD6D6A3E8u, 0xCB61B38Cu,
                                        0x9B64C2B0u, 0x86D3D2D4u, 0xA00AE278u, 0xBDBDF21Cu};

uint32_t bt_crc32(uint32_t crc, const void *buf, size_t len) {
  const unsigned char *p = (const unsigned char *)buf;
  size_t i;
  if (p == NULL) return crc;
  crc = ~crc;
  for (i = 0; i < len; i++) {
    crc ^= p[i];
    crc = (crc >> 4) ^ crc_nibble[crc & 15u];
    crc = (crc >> 4) ^ crc_nibble[crc & 15u];
  }
  return ~crc;
}
