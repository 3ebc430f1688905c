#pragma once

#include <string>
#include <vector>

namespace stairnet {
namespace synth {

// A minimal streaming JSON writer (objects, arrays, strings, numbers, booleans), indented two
// spaces with short numeric arrays on one line. Numbers are written with %.9g, which round-trips
// floats and is identical for identical doubles; non-finite numbers become null.
class JsonWriter {
 public:
  JsonWriter& beginObject();
  JsonWriter& endObject();
  JsonWriter& beginArray();
  JsonWriter& endArray();
  // The next value's key (inside an object).
  JsonWriter& key(const std::string& name);
  JsonWriter& value(const std::string& text);
  JsonWriter& value(const char* text) { return value(std::string(text)); }
  JsonWriter& value(double number);
  JsonWriter& value(int number);
  JsonWriter& value(long long number);
  JsonWriter& value(unsigned long long number);
  JsonWriter& value(bool flag);
  // A numeric array on one line.
  JsonWriter& numbers(const double* values, int count);
  JsonWriter& numbers(const std::vector<double>& values) {
    return numbers(values.data(), static_cast<int>(values.size()));
  }

  // The document; throws std::logic_error when objects or arrays are still open.
  const std::string& str() const;

  static std::string escape(const std::string& text);

 private:
  void beforeValue();
  void newline();

  std::string out_;
  struct Level {
    bool is_object;
    int count;
  };
  std::vector<Level> stack_;
  bool after_key_ = false;
};

}  // namespace synth
}  // namespace stairnet
