#include "ilm/config/runtime_files.hpp"

#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>

namespace ilm {

std::string safe_file_name(std::string text) {
  for (char& ch : text)
    if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '-' && ch != '_') ch = '_';
  return text;
}

std::string runtime_file_path(const std::string& process, const std::string& robot_id, int domain) {
  const char* runtime_dir = std::getenv("XDG_RUNTIME_DIR");
  const std::string dir = runtime_dir && *runtime_dir ? runtime_dir : "/tmp";
  return dir + "/ilm-" + process + "-" + safe_file_name(robot_id) + "-domain" + std::to_string(domain) +
         ".json";
}

bool write_file_atomically(const std::string& path, const std::string& text, std::string& error) {
  // Unique per process: two instances alive at once (a hand-over) never write one temporary file.
  const std::string temporary = path + ".tmp" + std::to_string(::getpid());
  {
    std::ofstream out(temporary, std::ios::trunc);
    if (!(out << text)) {
      error = "cannot write " + temporary;
      return false;
    }
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    error = "cannot rename " + temporary + " to " + path + ": " + std::strerror(errno);
    std::remove(temporary.c_str());
    return false;
  }
  return true;
}

}  // namespace ilm
