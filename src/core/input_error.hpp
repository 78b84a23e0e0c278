// The one error type for bad input files: it names the file and the problem,
// so the CLI can print one line "pushview: <file>: <problem>" and exit 2.
#pragma once

#include <cstdio>
#include <stdexcept>
#include <string>

namespace pushview {

// `text` on one line: control characters (a newline or tab in a file name,
// say) written as \n, \r, \t or \xHH, so an error stays one line.
inline std::string one_line(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if (c >= 0x20 && c != 0x7f) {
      out += ch;
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\t') {
      out += "\\t";
    } else {
      char buf[5];
      std::snprintf(buf, sizeof buf, "\\x%02X", c);
      out += buf;
    }
  }
  return out;
}

class InputError : public std::runtime_error {
 public:
  InputError(std::string file, const std::string& problem)
      : std::runtime_error(one_line(file + ": " + problem)), file_(std::move(file)), problem_(problem) {}
  const std::string& file() const { return file_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string file_;
  std::string problem_;
};

}  // namespace pushview
