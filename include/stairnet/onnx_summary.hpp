#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace stairnet {

// What the C++ side needs to know about an ONNX file without linking protobuf: metadata_props,
// the opset, and the graph's declared inputs/outputs with their static shapes.
struct OnnxTensorInfo {
  std::string name;
  // -1 for a symbolic or missing dimension.
  std::vector<int64_t> dims;
};

struct OnnxSummary {
  std::map<std::string, std::string> metadata;
  int64_t opset = 0;
  // The inputs that must be fed: graph inputs that are not also initializers (old exporters list
  // every weight as an input).
  std::vector<OnnxTensorInfo> inputs;
  std::vector<OnnxTensorInfo> outputs;
};

// Reads the summary by walking the protobuf wire format of ModelProto. Throws ModelError (see
// model.hpp) naming the file when it cannot be read or is not an ONNX model.
OnnxSummary readOnnxSummary(const std::string& path);

}  // namespace stairnet
