// The project's one JSON writer: string quoting and a small object builder
// (keys in insertion order, values already formatted or added by type).
// `handeye bench --json` writes its rows with it, and YAML's double-quoted
// strings in dataset, result and report-data files are quoted by JsonQuote
// too (a JSON string is a valid YAML double-quoted scalar).
#ifndef HANDEYE_IO_FORMATS_JSON_WRITER_H_
#define HANDEYE_IO_FORMATS_JSON_WRITER_H_

#include <string>
#include <vector>

namespace handeye {

// `text` as a double-quoted JSON string: \" \\ \n \t \r, and every other
// control character (and DEL, which YAML requires escaped) as \u00XX.
// Bytes >= 0x80 are copied, so UTF-8 text stays as it is.
std::string JsonQuote(const std::string& text);

// A number with 6 significant digits (printf %.6g); non-finite -> null.
std::string JsonNumber(double value);

class JsonObject {
 public:
  JsonObject& Add(const std::string& key, double value);
  JsonObject& Add(const std::string& key, int value);
  JsonObject& Add(const std::string& key, bool value);
  JsonObject& Add(const std::string& key, const std::string& value);
  JsonObject& Add(const std::string& key, const char* value);
  JsonObject& Add(const std::string& key, const JsonObject& value);
  // `json` must already be JSON text (a number, string, array or object).
  JsonObject& Raw(const std::string& key, const std::string& json);
  // {"key": value, ...} on one line; {} when empty.
  std::string Str() const;

  static std::string Quote(const std::string& text) { return JsonQuote(text); }

 private:
  std::vector<std::string> fields_;
};

}  // namespace handeye

#endif  // HANDEYE_IO_FORMATS_JSON_WRITER_H_
