// File helpers of the sweep module (files.hpp).
#include "swarmdrive/sweep/files.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include "swarmdrive/common/error.hpp"

namespace swarmdrive::sweep {

void write_file_atomic(const std::string& path, const std::string& content) {
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw Error(tmp + ": cannot open for writing (" + std::strerror(errno) + ")");
  std::size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const std::string why = std::strerror(errno);
      ::close(fd);
      throw Error(tmp + ": cannot write (" + why + ")");
    }
    done += static_cast<std::size_t>(n);
  }
  ::fsync(fd);
  if (::close(fd) != 0) throw Error(tmp + ": cannot write (" + std::strerror(errno) + ")");
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    throw Error(path + ": cannot replace (" + std::strerror(errno) + ")");
  }
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open file (" + std::strerror(errno) + ")");
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

}  // namespace swarmdrive::sweep
