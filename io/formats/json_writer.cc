#include "io/formats/json_writer.h"

#include <cmath>
#include <cstdio>

namespace handeye {

std::string JsonQuote(const std::string& text) {
  std::string out = "\"";
  for (const char ch : text) {
    const unsigned char c = static_cast<unsigned char>(ch);
    switch (ch) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\r':
        out += "\\r";
        break;
      default:
        if (c < 0x20 || c == 0x7f) {
          char escaped[8];
          std::snprintf(escaped, sizeof(escaped), "\\u%04x", c);
          out += escaped;
        } else {
          out += ch;
        }
    }
  }
  return out + "\"";
}

std::string JsonNumber(double value) {
  if (!std::isfinite(value)) return "null";
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.6g", value);
  return buffer;
}

JsonObject& JsonObject::Add(const std::string& key, double value) {
  return Raw(key, JsonNumber(value));
}

JsonObject& JsonObject::Add(const std::string& key, int value) {
  return Raw(key, std::to_string(value));
}

JsonObject& JsonObject::Add(const std::string& key, bool value) {
  return Raw(key, value ? "true" : "false");
}

JsonObject& JsonObject::Add(const std::string& key, const std::string& value) {
  return Raw(key, JsonQuote(value));
}

JsonObject& JsonObject::Add(const std::string& key, const char* value) {
  return Raw(key, JsonQuote(value));
}

JsonObject& JsonObject::Add(const std::string& key, const JsonObject& value) {
  return Raw(key, value.Str());
}

JsonObject& JsonObject::Raw(const std::string& key, const std::string& json) {
  fields_.push_back(JsonQuote(key) + ": " + json);
  return *this;
}

std::string JsonObject::Str() const {
  std::string out = "{";
  for (size_t i = 0; i < fields_.size(); ++i) {
    out += (i == 0 ? "" : ", ") + fields_[i];
  }
  return out + "}";
}

}  // namespace handeye
