#include "io/AtomicFile.h"

#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace quadcage {

namespace fs = std::filesystem;

static fs::path temporaryPathFor(const fs::path& target) {
  static std::atomic<unsigned> counter{0};
  // Hidden, unique, same folder (rename stays atomic), same extension (format by extension).
  std::string name = "." + target.stem().string() + ".tmp" + std::to_string(::getpid()) + "-" +
                     std::to_string(counter++) + target.extension().string();
  return target.parent_path() / name;
}

void writeFileAtomically(const std::string& path,
                         const std::function<void(const std::string& tmpPath)>& write) {
  fs::path target(path);
  if (target.filename().empty()) throw std::runtime_error(path + ": not a file name");
  fs::path folder = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  if (!fs::is_directory(folder)) throw std::runtime_error(path + ": folder " + folder.string() + " does not exist");
  fs::path tmp = temporaryPathFor(target);
  try {
    write(tmp.string());
    if (!fs::exists(tmp)) throw std::runtime_error(path + ": writer produced no file");
    std::error_code ec;
    fs::rename(tmp, target, ec);
    if (ec) throw std::runtime_error(path + ": cannot rename temporary file: " + ec.message());
  } catch (...) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw;
  }
}

void writeTextFileAtomically(const std::string& path, const std::string& content) {
  writeFileAtomically(path, [&](const std::string& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    out << content;
    out.close();
    if (!out) throw std::runtime_error(path + ": write failed");
  });
}

}  // namespace quadcage
