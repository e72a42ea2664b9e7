#pragma once
// An input file (a session, a stroke) that cannot be used: missing, damaged, from
// another format version. The message names the file; the CLI exits with "bad input".
#include <stdexcept>
#include <string>

namespace quadcage {

class InputFileError : public std::runtime_error {
 public:
  InputFileError(const std::string& file, const std::string& message)
      : std::runtime_error(file + ": " + message), file_(file) {}
  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

}  // namespace quadcage
