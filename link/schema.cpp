#include "link/schema.hpp"

#include <cstring>

#include <fmt/format.h>

#include "link/crc32.hpp"
#include "link/frame_codec.hpp"

namespace fsvf::link {
namespace {

std::uint32_t HashText(const std::string& s) {
  return Crc32c({reinterpret_cast<const std::uint8_t*>(s.data()), s.size()});
}

// Raw bits of one element, widened to 64 bits (sign is irrelevant: only the low bytes go out).
std::uint64_t LoadBits(const std::uint8_t* p, std::size_t size) {
  switch (size) {
    case 8: {
      std::uint64_t v = 0;
      std::memcpy(&v, p, 8);
      return v;
    }
    case 4: {
      std::uint32_t v = 0;
      std::memcpy(&v, p, 4);
      return v;
    }
    default:
      return *p;
  }
}

void StoreBits(std::uint8_t* p, std::size_t size, std::uint64_t v) {
  switch (size) {
    case 8:
      std::memcpy(p, &v, 8);
      return;
    case 4: {
      const auto w = static_cast<std::uint32_t>(v);
      std::memcpy(p, &w, 4);
      return;
    }
    default:
      *p = static_cast<std::uint8_t>(v);
  }
}

std::int64_t AsSigned(FieldType t, std::uint64_t bits) {
  // i8 is sign-extended from its byte; every other type's bits are the value's.
  if (t == FieldType::kI8) return static_cast<std::int8_t>(static_cast<std::uint8_t>(bits));
  return static_cast<std::int64_t>(bits);
}

}  // namespace

std::string_view TypeName(FieldType t) {
  switch (t) {
    case FieldType::kI64: return "i64";
    case FieldType::kU32: return "u32";
    case FieldType::kI8: return "i8";
    case FieldType::kU8: return "u8";
    case FieldType::kF64: return "f64";
  }
  return "?";
}

std::string CanonicalSchema(const MessageDesc& m) {
  std::string s = fmt::format("{} v{} id {}:", m.name, m.version, static_cast<int>(m.id));
  for (const FieldDesc& f : m.fields) {
    s += fmt::format(" {}:{}[{}]:{};", f.name, TypeName(f.type), f.count, f.unit);
  }
  return s;
}

std::uint32_t MessageHash(const MessageDesc& m) { return HashText(CanonicalSchema(m)); }

std::uint32_t SchemaHash(std::span<const MessageDesc> messages) {
  std::string s = fmt::format("frame v{};", kFrameVersion);
  for (const MessageDesc& m : messages) s += fmt::format("{:08x};", MessageHash(m));
  return HashText(s);
}

std::size_t SerializeFields(const MessageDesc& m, const void* msg_bytes,
                            std::span<std::uint8_t> out) {
  const std::size_t n = PayloadSize(m);
  if (out.size() < n) return 0;
  const auto* src = static_cast<const std::uint8_t*>(msg_bytes);
  std::uint8_t* dst = out.data();
  for (const FieldDesc& f : m.fields) {
    const std::size_t w = WireSize(f.type);
    for (std::size_t i = 0; i < f.count; ++i) {
      const std::uint64_t bits = LoadBits(src + f.offset + i * f.cpp_size, f.cpp_size);
      for (std::size_t b = 0; b < w; ++b) *dst++ = static_cast<std::uint8_t>((bits >> (8 * b)) & 0xFFU);
    }
  }
  return n;
}

DeserializeStatus DeserializeFields(const MessageDesc& m, std::span<const std::uint8_t> in,
                                    void* msg_bytes, std::size_t* bad_field) {
  if (in.size() != PayloadSize(m)) return DeserializeStatus::kBadLength;
  // Validate everything first so that a rejected payload leaves the output untouched.
  const std::uint8_t* src = in.data();
  for (std::size_t k = 0; k < m.fields.size(); ++k) {
    const FieldDesc& f = m.fields[k];
    const std::size_t w = WireSize(f.type);
    for (std::size_t i = 0; i < f.count; ++i, src += w) {
      if (f.type == FieldType::kF64) continue;
      std::uint64_t bits = 0;
      for (std::size_t b = 0; b < w; ++b) bits |= static_cast<std::uint64_t>(src[b]) << (8 * b);
      const std::int64_t v = AsSigned(f.type, bits);
      if (v < f.min || v > f.max) {
        if (bad_field != nullptr) *bad_field = k;
        return DeserializeStatus::kBadValue;
      }
    }
  }
  src = in.data();
  auto* dst = static_cast<std::uint8_t*>(msg_bytes);
  for (const FieldDesc& f : m.fields) {
    const std::size_t w = WireSize(f.type);
    for (std::size_t i = 0; i < f.count; ++i, src += w) {
      std::uint64_t bits = 0;
      for (std::size_t b = 0; b < w; ++b) bits |= static_cast<std::uint64_t>(src[b]) << (8 * b);
      StoreBits(dst + f.offset + i * f.cpp_size, f.cpp_size, bits);
    }
  }
  return DeserializeStatus::kOk;
}

}  // namespace fsvf::link
