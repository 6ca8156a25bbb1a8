#include "ilm/dds/shm_segments.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <filesystem>
#include <system_error>

namespace ilm::dds {
namespace {

namespace fs = std::filesystem;

constexpr std::string_view kPrefix = "fastrtps_", kLockSuffix = "_el";

/// True when nobody holds the flock() of `lock_file` (taking it for a moment proves it).
bool unlocked(const fs::path& lock_file) {
  const int fd = ::open(lock_file.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;  // gone meanwhile, or not ours to judge
  const bool free = ::flock(fd, LOCK_EX | LOCK_NB) == 0;
  if (free) ::flock(fd, LOCK_UN);
  ::close(fd);
  return free;
}

}  // namespace

std::vector<std::string> orphaned_shm_segments(const std::string& dir, std::chrono::seconds min_age) {
  std::vector<std::string> orphans;
  std::error_code error;
  const auto now = fs::file_time_type::clock::now();
  for (const auto& entry : fs::directory_iterator(dir, error)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(kPrefix, 0) != 0 || name.size() <= kPrefix.size() + kLockSuffix.size() ||
        name.compare(name.size() - kLockSuffix.size(), kLockSuffix.size(), kLockSuffix) != 0)
      continue;
    std::error_code time_error;
    const auto written = fs::last_write_time(entry.path(), time_error);
    if (time_error || now - written < min_age) continue;
    if (unlocked(entry.path())) orphans.push_back(name.substr(0, name.size() - kLockSuffix.size()));
  }
  return orphans;
}

std::size_t remove_orphaned_shm_segments(const std::string& dir, std::chrono::seconds min_age) {
  const std::vector<std::string> orphans = orphaned_shm_segments(dir, min_age);
  for (const std::string& segment : orphans) {
    std::error_code ignored;  // any of the three may be missing
    fs::remove(fs::path(dir) / segment, ignored);
    fs::remove(fs::path(dir) / ("sem." + segment + "_mutex"), ignored);
    fs::remove(fs::path(dir) / (segment + std::string(kLockSuffix)), ignored);
  }
  return orphans.size();
}

}  // namespace ilm::dds
