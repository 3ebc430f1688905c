#include "stairnet/onnx_summary.hpp"

#include <fstream>
#include <iterator>
#include <set>
#include <string>

#include "stairnet/model.hpp"

namespace stairnet {
namespace {

// The protobuf wire format (https://protobuf.dev/programming-guides/encoding/): every field is a
// varint key (field_number << 3 | wire_type) followed by its payload.
enum WireType : int {
  kVarint = 0,
  kFixed64 = 1,
  kLengthDelimited = 2,
  kStartGroup = 3,
  kEndGroup = 4,
  kFixed32 = 5,
};

// Nesting of deprecated groups is unbounded in the format; a limit keeps corrupt files from
// exhausting the stack.
constexpr int kMaxGroupDepth = 64;

// Thrown inside the parser; readOnnxSummary turns it into a ModelError naming the file.
struct WireError {
  std::string what;
};

struct Field {
  int number = 0;
  int wire_type = 0;
  uint64_t varint = 0;         // kVarint payload
  const char* data = nullptr;  // kLengthDelimited payload
  size_t size = 0;
};

// Reads one message's fields in order. All reads are bounds-checked against the message's end.
class MessageReader {
 public:
  MessageReader(const char* begin, size_t size, const char* file_begin, const char* message)
      : pos_(begin), end_(begin + size), file_begin_(file_begin), message_(message) {}

  bool done() const { return pos_ >= end_; }

  Field next() {
    const uint64_t key = readVarint("field key");
    Field field;
    field.wire_type = static_cast<int>(key & 7u);
    const uint64_t number = key >> 3;
    if (number == 0 || number > (1u << 29) - 1) {
      fail("invalid field number " + std::to_string(number));
    }
    field.number = static_cast<int>(number);
    switch (field.wire_type) {
      case kVarint:
        field.varint = readVarint("varint field " + std::to_string(field.number));
        break;
      case kFixed64:
        skip(8, field.number);
        break;
      case kFixed32:
        skip(4, field.number);
        break;
      case kLengthDelimited: {
        const uint64_t length = readVarint("length of field " + std::to_string(field.number));
        if (length > static_cast<uint64_t>(end_ - pos_)) {
          fail("field " + std::to_string(field.number) + " claims " + std::to_string(length) +
               " bytes but only " + std::to_string(end_ - pos_) + " remain");
        }
        field.data = pos_;
        field.size = static_cast<size_t>(length);
        pos_ += length;
        break;
      }
      case kStartGroup:
        skipGroup(field.number, 1);
        break;
      case kEndGroup:
        fail("end-group marker for field " + std::to_string(field.number) + " without a start");
        break;
      default:
        fail("invalid wire type " + std::to_string(field.wire_type) + " for field " +
             std::to_string(field.number));
    }
    return field;
  }

  // Checks that a known field has the wire type the schema gives it.
  void expect(const Field& field, int wire_type, const char* field_name) const {
    if (field.wire_type != wire_type) {
      fail(std::string(field_name) + " has wire type " + std::to_string(field.wire_type) +
           ", expected " + std::to_string(wire_type));
    }
  }

  MessageReader sub(const Field& field, const char* message) const {
    return MessageReader(field.data, field.size, file_begin_, message);
  }

  [[noreturn]] void fail(const std::string& what) const {
    throw WireError{std::string(message_) + " at byte " + std::to_string(pos_ - file_begin_) +
                    ": " + what};
  }

 private:
  uint64_t readVarint(const std::string& what) {
    uint64_t value = 0;
    for (int shift = 0; shift < 64; shift += 7) {
      if (pos_ >= end_) fail("truncated " + what);
      const auto byte = static_cast<uint8_t>(*pos_++);
      value |= static_cast<uint64_t>(byte & 0x7fu) << shift;
      if ((byte & 0x80u) == 0) return value;
    }
    fail("malformed " + what + " (varint longer than 10 bytes)");
  }

  void skip(size_t bytes, int number) {
    if (bytes > static_cast<size_t>(end_ - pos_)) {
      fail("truncated fixed-size field " + std::to_string(number));
    }
    pos_ += bytes;
  }

  void skipGroup(int group_number, int depth) {
    if (depth > kMaxGroupDepth) fail("groups nested too deeply");
    while (true) {
      if (done()) fail("unterminated group " + std::to_string(group_number));
      const uint64_t key = readVarint("field key");
      const int wire_type = static_cast<int>(key & 7u);
      const auto number = static_cast<int>(key >> 3);
      switch (wire_type) {
        case kVarint:
          readVarint("varint field " + std::to_string(number));
          break;
        case kFixed64:
          skip(8, number);
          break;
        case kFixed32:
          skip(4, number);
          break;
        case kLengthDelimited: {
          const uint64_t length = readVarint("length of field " + std::to_string(number));
          if (length > static_cast<uint64_t>(end_ - pos_)) fail("truncated field in group");
          pos_ += length;
          break;
        }
        case kStartGroup:
          skipGroup(number, depth + 1);
          break;
        case kEndGroup:
          if (number != group_number) fail("mismatched end-group marker");
          return;
        default:
          fail("invalid wire type " + std::to_string(wire_type) + " in group");
      }
    }
  }

  const char* pos_;
  const char* end_;
  const char* file_begin_;
  const char* message_;
};

std::string asString(const Field& field) { return std::string(field.data, field.size); }

// TensorShapeProto.Dimension: dim_value = 1 (int64), dim_param = 2 (string). Symbolic or absent
// dimensions become -1.
int64_t readDimension(MessageReader reader) {
  int64_t value = -1;
  while (!reader.done()) {
    const Field field = reader.next();
    if (field.number == 1) {
      reader.expect(field, kVarint, "Dimension.dim_value");
      value = static_cast<int64_t>(field.varint);
      if (value < 0) value = -1;
    } else if (field.number == 2) {
      value = -1;
    }
  }
  return value;
}

// ValueInfoProto: name = 1, type = 2 -> TypeProto.tensor_type = 1 -> shape = 2 -> dim = 1.
OnnxTensorInfo readValueInfo(MessageReader reader) {
  OnnxTensorInfo info;
  while (!reader.done()) {
    const Field field = reader.next();
    if (field.number == 1) {
      reader.expect(field, kLengthDelimited, "ValueInfoProto.name");
      info.name = asString(field);
    } else if (field.number == 2) {
      reader.expect(field, kLengthDelimited, "ValueInfoProto.type");
      MessageReader type = reader.sub(field, "TypeProto");
      while (!type.done()) {
        const Field type_field = type.next();
        if (type_field.number != 1) continue;
        type.expect(type_field, kLengthDelimited, "TypeProto.tensor_type");
        MessageReader tensor = type.sub(type_field, "TypeProto.Tensor");
        while (!tensor.done()) {
          const Field tensor_field = tensor.next();
          if (tensor_field.number != 2) continue;
          tensor.expect(tensor_field, kLengthDelimited, "TypeProto.Tensor.shape");
          MessageReader shape = tensor.sub(tensor_field, "TensorShapeProto");
          info.dims.clear();
          while (!shape.done()) {
            const Field dim = shape.next();
            if (dim.number != 1) continue;
            shape.expect(dim, kLengthDelimited, "TensorShapeProto.dim");
            info.dims.push_back(readDimension(shape.sub(dim, "TensorShapeProto.Dimension")));
          }
        }
      }
    }
  }
  return info;
}

// TensorProto.name = 8; only the name of an initializer matters here.
std::string readInitializerName(MessageReader reader) {
  std::string name;
  while (!reader.done()) {
    const Field field = reader.next();
    if (field.number == 8) {
      reader.expect(field, kLengthDelimited, "TensorProto.name");
      name = asString(field);
    }
  }
  return name;
}

// GraphProto: initializer = 5, input = 11, output = 12.
void readGraph(MessageReader reader, OnnxSummary& summary) {
  std::vector<OnnxTensorInfo> inputs;
  std::set<std::string> initializers;
  while (!reader.done()) {
    const Field field = reader.next();
    if (field.number == 5) {
      reader.expect(field, kLengthDelimited, "GraphProto.initializer");
      initializers.insert(readInitializerName(reader.sub(field, "TensorProto")));
    } else if (field.number == 11) {
      reader.expect(field, kLengthDelimited, "GraphProto.input");
      inputs.push_back(readValueInfo(reader.sub(field, "ValueInfoProto")));
    } else if (field.number == 12) {
      reader.expect(field, kLengthDelimited, "GraphProto.output");
      summary.outputs.push_back(readValueInfo(reader.sub(field, "ValueInfoProto")));
    }
  }
  // Old exporters list every weight as a graph input too; only the real inputs are fed.
  for (auto& input : inputs) {
    if (initializers.count(input.name) == 0) summary.inputs.push_back(std::move(input));
  }
}

// OperatorSetIdProto: domain = 1, version = 2. The default domain is "" (or "ai.onnx").
void readOpset(MessageReader reader, OnnxSummary& summary) {
  std::string domain;
  int64_t version = 0;
  while (!reader.done()) {
    const Field field = reader.next();
    if (field.number == 1) {
      reader.expect(field, kLengthDelimited, "OperatorSetIdProto.domain");
      domain = asString(field);
    } else if (field.number == 2) {
      reader.expect(field, kVarint, "OperatorSetIdProto.version");
      version = static_cast<int64_t>(field.varint);
    }
  }
  if (domain.empty() || domain == "ai.onnx") summary.opset = version;
}

// StringStringEntryProto: key = 1, value = 2.
void readMetadataEntry(MessageReader reader, OnnxSummary& summary) {
  std::string key;
  std::string value;
  while (!reader.done()) {
    const Field field = reader.next();
    if (field.number == 1) {
      reader.expect(field, kLengthDelimited, "StringStringEntryProto.key");
      key = asString(field);
    } else if (field.number == 2) {
      reader.expect(field, kLengthDelimited, "StringStringEntryProto.value");
      value = asString(field);
    }
  }
  summary.metadata[key] = value;
}

// ModelProto: ir_version = 1, graph = 7, opset_import = 8, metadata_props = 14.
OnnxSummary readModel(const std::string& bytes) {
  OnnxSummary summary;
  MessageReader reader(bytes.data(), bytes.size(), bytes.data(), "ModelProto");
  bool has_ir_version = false;
  bool has_graph = false;
  while (!reader.done()) {
    const Field field = reader.next();
    switch (field.number) {
      case 1:
        reader.expect(field, kVarint, "ModelProto.ir_version");
        has_ir_version = true;
        break;
      case 7:
        reader.expect(field, kLengthDelimited, "ModelProto.graph");
        readGraph(reader.sub(field, "GraphProto"), summary);
        has_graph = true;
        break;
      case 8:
        reader.expect(field, kLengthDelimited, "ModelProto.opset_import");
        readOpset(reader.sub(field, "OperatorSetIdProto"), summary);
        break;
      case 14:
        reader.expect(field, kLengthDelimited, "ModelProto.metadata_props");
        readMetadataEntry(reader.sub(field, "StringStringEntryProto"), summary);
        break;
      default:
        break;
    }
  }
  if (!has_ir_version || !has_graph) {
    throw WireError{std::string("no ") + (has_ir_version ? "graph" : "ir_version") +
                    " field in ModelProto"};
  }
  return summary;
}

}  // namespace

OnnxSummary readOnnxSummary(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw ModelError("cannot open ONNX model file '" + path + "'");
  std::string bytes((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  if (file.bad()) throw ModelError("cannot read ONNX model file '" + path + "'");
  try {
    return readModel(bytes);
  } catch (const WireError& error) {
    throw ModelError("'" + path +
                     "' is not a valid ONNX model (truncated or corrupt): " + error.what);
  }
}

}  // namespace stairnet
