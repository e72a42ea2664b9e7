#pragma once
// Base64 (RFC 4648, with padding) for data: URIs in the self-contained HTML report.
#include <string>

namespace quadcage {

std::string base64Encode(const std::string& bytes);
// Throws std::invalid_argument on characters outside the alphabet or a bad length.
std::string base64Decode(const std::string& text);

}  // namespace quadcage
