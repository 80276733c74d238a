#include "progress.hpp"

#include <cstdio>
#include <unistd.h>

namespace reuleaux::cli {

TerminalProgress::TerminalProgress(bool wanted, std::string subject) : on_(wanted && isatty(STDERR_FILENO)), subject_(std::move(subject)) {}

TerminalProgress::~TerminalProgress() { clear(); }

util::Progress TerminalProgress::callback() {
  if (!on_) return {};
  return [this](const std::string& stage, double fraction) {
    // \r and "erase to the end of the line" (ECMA-48 EL), so that a shorter line leaves no tail.
    if (fraction >= 0)
      std::fprintf(stderr, "\r\033[K%s: %s … %.0f %%", subject_.c_str(), stage.c_str(), 100 * fraction);
    else
      std::fprintf(stderr, "\r\033[K%s: %s …", subject_.c_str(), stage.c_str());
    std::fflush(stderr);
    drawn_ = true;
  };
}

void TerminalProgress::clear() {
  if (!drawn_) return;
  std::fputs("\r\033[K", stderr);
  std::fflush(stderr);
  drawn_ = false;
}

}  // namespace reuleaux::cli
