// Errors of the FAP layer: every bad input names the file, the line and the reason.
#pragma once

#include <stdexcept>
#include <string>

#include "fap/fap_text.h"

namespace fapmuscle {

/// A malformed .fap (or .fdp) file. what() is "file:line: reason" ("file: reason" when the
/// problem is not tied to a line, line == 0). Bytes of the file that are not UTF-8 are written
/// as "\xNN" in file() and reason(), so the message always reaches Python as text.
class FapFormatError : public std::runtime_error {
 public:
  FapFormatError(const std::string& file, int line, const std::string& reason)
      : std::runtime_error(format(printable_text(file), line, printable_text(reason))),
        file_(printable_text(file)),
        line_(line),
        reason_(printable_text(reason)) {}

  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& reason() const { return reason_; }

 private:
  static std::string format(const std::string& file, int line, const std::string& reason) {
    return line > 0 ? file + ":" + std::to_string(line) + ": " + reason : file + ": " + reason;
  }
  std::string file_;
  int line_;
  std::string reason_;
};

/// A file that cannot be opened, read or written (maps to Python's OSError).
class FapIoError : public std::runtime_error {
 public:
  FapIoError(const std::string& path, const std::string& reason, int err = 0)
      : std::runtime_error(path + ": " + reason), path_(path), errno_(err) {}
  const std::string& path() const { return path_; }
  int error_number() const { return errno_; }

 private:
  std::string path_;
  int errno_;
};

}  // namespace fapmuscle
