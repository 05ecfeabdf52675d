// A minimal JSON object builder for `handeye bench --json`: one object per
// row, keys in insertion order; non-finite numbers become null.
#ifndef HANDEYE_TOOLS_BENCH_BENCH_JSON_H_
#define HANDEYE_TOOLS_BENCH_BENCH_JSON_H_

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace handeye {

class JsonObject {
 public:
  JsonObject& Add(const std::string& key, double value) {
    if (!std::isfinite(value)) return Raw(key, "null");
    char buffer[32];
    std::snprintf(buffer, sizeof(buffer), "%.6g", value);
    return Raw(key, buffer);
  }
  JsonObject& Add(const std::string& key, int value) {
    return Raw(key, std::to_string(value));
  }
  JsonObject& Add(const std::string& key, bool value) {
    return Raw(key, value ? "true" : "false");
  }
  JsonObject& Add(const std::string& key, const std::string& value) {
    return Raw(key, Quote(value));
  }
  JsonObject& Add(const std::string& key, const char* value) {
    return Raw(key, Quote(value));
  }
  JsonObject& Add(const std::string& key, const JsonObject& value) {
    return Raw(key, value.Str());
  }
  JsonObject& Raw(const std::string& key, const std::string& json) {
    fields_.push_back(Quote(key) + ": " + json);
    return *this;
  }
  std::string Str() const {
    std::string out = "{";
    for (size_t i = 0; i < fields_.size(); ++i) {
      out += (i == 0 ? "" : ", ") + fields_[i];
    }
    return out + "}";
  }

  static std::string Quote(const std::string& s) {
    std::string out = "\"";
    for (char c : s) {
      if (c == '"' || c == '\\') {
        out += '\\';
        out += c;
      } else if (static_cast<unsigned char>(c) < 0x20) {
        char buffer[8];
        std::snprintf(buffer, sizeof(buffer), "\\u%04x", c);
        out += buffer;
      } else {
        out += c;
      }
    }
    return out + "\"";
  }

 private:
  std::vector<std::string> fields_;
};

}  // namespace handeye

#endif  // HANDEYE_TOOLS_BENCH_BENCH_JSON_H_
