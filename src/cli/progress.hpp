// Long work drawn as one line on a terminal: the stage and how far along it is, redrawn in place
// and cleared when done. Nothing when standard error is not a terminal or the output is JSON.
#pragma once

#include <reuleaux/util/progress.hpp>

#include <string>

namespace reuleaux::cli {

class TerminalProgress {
 public:
  /// Draws only when `wanted` and standard error is a terminal; `subject` (a file name) leads the line.
  TerminalProgress(bool wanted, std::string subject);
  ~TerminalProgress();
  TerminalProgress(const TerminalProgress&) = delete;
  TerminalProgress& operator=(const TerminalProgress&) = delete;

  /// The callback for the library's options (empty when not drawing). It refers to this object.
  util::Progress callback();
  /// Erases the line, so that what is printed next starts on a clean one.
  void clear();

 private:
  bool on_ = false, drawn_ = false;
  std::string subject_;
};

}  // namespace reuleaux::cli
