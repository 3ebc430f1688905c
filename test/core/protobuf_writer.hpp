#pragma once

#include <cstdint>
#include <fstream>
#include <string>

// Minimal protobuf wire-format encoding for building ONNX test files by hand.
namespace stairnet {
namespace test {

inline std::string varint(uint64_t value) {
  std::string bytes;
  do {
    uint8_t byte = value & 0x7f;
    value >>= 7;
    if (value != 0) byte |= 0x80;
    bytes.push_back(static_cast<char>(byte));
  } while (value != 0);
  return bytes;
}

inline std::string key(int field, int wire_type) {
  return varint(static_cast<uint64_t>(field) << 3 | static_cast<uint64_t>(wire_type));
}

inline std::string varintField(int field, uint64_t value) { return key(field, 0) + varint(value); }

inline std::string bytesField(int field, const std::string& payload) {
  return key(field, 2) + varint(payload.size()) + payload;
}

// ModelProto.metadata_props entry (field 14: StringStringEntryProto key = 1, value = 2).
inline std::string metadataEntry(const std::string& name, const std::string& value) {
  return bytesField(14, bytesField(1, name) + bytesField(2, value));
}

inline std::string readFile(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
}

inline void writeFile(const std::string& path, const std::string& bytes) {
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  file.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

}  // namespace test
}  // namespace stairnet
