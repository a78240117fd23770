#pragma once
// The reason in a nlohmann::json exception's message, without its "[json.exception.<kind>.<id>] "
// prefix, for errors that name the file being read.
#include <cstring>
#include <exception>
#include <string>

namespace flsim {

inline std::string jsonReason(const std::exception& e) {
  const char* what = e.what();
  if (std::strncmp(what, "[json.exception.", 16) == 0)
    if (const char* end = std::strstr(what, "] ")) return end + 2;
  return what;
}

}  // namespace flsim
