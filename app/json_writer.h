// JSON text written as it is produced, exactly as nlohmann::json's dump(2) would write the
// same document: two spaces an indentation level, "key": value, the numbers and the string
// escaping of its serializer, "[]" and "{}" when empty. For the large parts of the summaries
// (an entry a speed) without building their tree; small parts may be given as json values.
// The caller writes an object's keys in sorted order (nlohmann's objects are sorted maps).
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace kytoon::app {

class JsonWriter {
 public:
  explicit JsonWriter(std::string& out) : out_(out) {}

  JsonWriter& begin_object();
  JsonWriter& end_object();
  JsonWriter& begin_array();
  JsonWriter& end_array();
  // The next member of the current object.
  JsonWriter& key(std::string_view name);

  JsonWriter& string(std::string_view s);
  JsonWriter& number(double x);  // "null" if not finite, as nlohmann writes it
  JsonWriter& number(const std::optional<double>& x);  // null if absent
  JsonWriter& integer(std::int64_t n);
  JsonWriter& boolean(bool b);
  JsonWriter& null();
  // A whole value as nlohmann::json dumps it, indented at the current level.
  JsonWriter& value(const nlohmann::json& j);

 private:
  void before_value();  // separator and indentation of an array element
  void newline_indent(std::size_t depth);
  void close(char bracket);
  struct Level {
    bool array;
    std::size_t count;
  };
  std::string& out_;
  std::vector<Level> stack_;
};

}  // namespace kytoon::app
