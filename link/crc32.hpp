#pragma once
// CRC-32C (Castagnoli, reflected polynomial 0x82F63B78, init and final xor 0xFFFFFFFF).
//
// Why 32-bit Castagnoli rather than IEEE 802.3: for the frame lengths of this link (40..268 bytes)
// CRC-32C keeps Hamming distance 6 up to 5243 data bits, IEEE only distance 5 beyond 2974 bits and
// 4 beyond 91607 (Koopman 2002); both detect every burst up to 32 bits. A 16-bit CRC lets ~1e-7..1e-6
// corrupted frames per frame through at BER 1e-3 (ENGINEERING_NOTES), 32 bits make it ~2^-32.
// Check value: Crc32c("123456789") == 0xE3069283.
#include <cstddef>
#include <cstdint>
#include <span>

namespace fsvf::link {

/// CRC of `data`; continue a running CRC by passing the previous result as `crc`.
[[nodiscard]] std::uint32_t Crc32c(std::span<const std::uint8_t> data, std::uint32_t crc = 0);

}  // namespace fsvf::link
