#include "app/json_writer.h"

#include "app/number_text.h"

namespace kytoon::app {

void JsonWriter::newline_indent(std::size_t depth) {
  out_ += '\n';
  out_.append(2 * depth, ' ');
}

void JsonWriter::before_value() {
  if (stack_.empty() || !stack_.back().array) return;  // top level, or after key()
  if (stack_.back().count++ > 0) out_ += ',';
  newline_indent(stack_.size());
}

JsonWriter& JsonWriter::begin_object() {
  before_value();
  out_ += '{';
  stack_.push_back({false, 0});
  return *this;
}

JsonWriter& JsonWriter::begin_array() {
  before_value();
  out_ += '[';
  stack_.push_back({true, 0});
  return *this;
}

void JsonWriter::close(char bracket) {
  const Level l = stack_.back();
  stack_.pop_back();
  if (l.count > 0) newline_indent(stack_.size());
  out_ += bracket;
}

JsonWriter& JsonWriter::end_object() {
  close('}');
  return *this;
}

JsonWriter& JsonWriter::end_array() {
  close(']');
  return *this;
}

JsonWriter& JsonWriter::key(std::string_view name) {
  Level& l = stack_.back();
  if (l.count++ > 0) out_ += ',';
  newline_indent(stack_.size());
  before_value();
  string(name);
  out_ += ": ";
  return *this;
}

JsonWriter& JsonWriter::string(std::string_view s) {
  before_value();
  // Printable ASCII is written as it is but for '"' and '\'; anything else (escapes, UTF-8
  // and its validation) by nlohmann's serializer itself.
  for (const char c : s)
    if (c < 0x20 || c == '"' || c == '\\' || static_cast<unsigned char>(c) >= 0x80) {
      out_ += nlohmann::json(std::string(s)).dump();
      return *this;
    }
  out_ += '"';
  out_ += s;
  out_ += '"';
  return *this;
}

JsonWriter& JsonWriter::number(double x) {
  before_value();
  char buf[kNumberTextBytes];
  out_.append(buf, write_json_number(buf, x));
  return *this;
}

JsonWriter& JsonWriter::number(const std::optional<double>& x) {
  return x ? number(*x) : null();
}

JsonWriter& JsonWriter::integer(std::int64_t n) {
  before_value();
  char buf[kNumberTextBytes];
  out_.append(buf, write_integer(buf, n));
  return *this;
}

JsonWriter& JsonWriter::boolean(bool b) {
  before_value();
  out_ += b ? "true" : "false";
  return *this;
}

JsonWriter& JsonWriter::null() {
  before_value();
  out_ += "null";
  return *this;
}

JsonWriter& JsonWriter::value(const nlohmann::json& j) {
  before_value();
  const std::string text = j.dump(2);
  // A dump has no line break inside its strings (they are escaped): every one starts a line
  // that takes the current level's indentation too.
  const std::size_t indent = 2 * stack_.size();
  std::size_t from = 0;
  for (std::size_t nl; (nl = text.find('\n', from)) != std::string::npos; from = nl + 1) {
    out_.append(text, from, nl + 1 - from);
    out_.append(indent, ' ');
  }
  out_.append(text, from, std::string::npos);
  return *this;
}

}  // namespace kytoon::app
