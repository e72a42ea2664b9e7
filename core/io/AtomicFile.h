#pragma once
// Every output file goes to a temporary next to its target and is renamed at the end,
// so an error or a kill never leaves a truncated file and never clobbers a good one.
#include <functional>
#include <string>

namespace quadcage {

// Calls write(tmpPath); on success renames tmpPath to path, on any exception removes
// tmpPath and rethrows. The temporary keeps the target's extension (writers that pick
// a format by extension still work). Throws std::runtime_error if the rename fails.
void writeFileAtomically(const std::string& path,
                         const std::function<void(const std::string& tmpPath)>& write);

// Convenience for text content.
void writeTextFileAtomically(const std::string& path, const std::string& content);

}  // namespace quadcage
