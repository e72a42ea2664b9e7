#include "TestPaths.h"

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace quadcage::test {

std::string samplePath(const std::string& name) { return std::string(QUADCAGE_SAMPLES_DIR) + "/" + name; }

std::string cliPath() {
#ifdef QUADCAGE_CLI_PATH
  return QUADCAGE_CLI_PATH;
#else
  return "quadcage";
#endif
}

std::string scratchDir(const std::string& testName) {
  namespace fs = std::filesystem;
  fs::path dir = fs::temp_directory_path() / ("quadcage-test-" + std::to_string(::getpid())) / testName;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

int runCommand(const std::string& command, std::string* output) {
  std::string full = "{ " + command + " ; } 2>&1";  // inner redirections win
  FILE* pipe = ::popen(full.c_str(), "r");
  if (!pipe) throw std::runtime_error("popen failed: " + command);
  std::string text;
  std::array<char, 4096> buffer{};
  size_t n = 0;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0) text.append(buffer.data(), n);
  int status = ::pclose(pipe);
  if (output) *output = text;
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void writeFile(const std::string& path, const std::string& content) {
  std::ofstream out(path, std::ios::binary);
  out << content;
}

bool fileExists(const std::string& path) { return std::filesystem::exists(path); }

}  // namespace quadcage::test
