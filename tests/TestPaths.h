#pragma once
// Paths the tests need: bundled samples, the CLI and viewer binaries, scratch folders.
#include <string>

namespace quadcage::test {

std::string samplePath(const std::string& name);  // samples/<name>
std::string cliPath();
// A fresh, empty folder for one test (removed at exit of the test binary is not needed:
// it lives under the build tree's temp folder).
std::string scratchDir(const std::string& testName);
// Runs a shell command, returns its exit status (0..255), stdout+stderr into *output.
int runCommand(const std::string& command, std::string* output = nullptr);
std::string readFile(const std::string& path);
void writeFile(const std::string& path, const std::string& content);
bool fileExists(const std::string& path);

}  // namespace quadcage::test
