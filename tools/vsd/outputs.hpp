// The files a command writes, checked before any work starts.
#pragma once

#include <initializer_list>
#include <string>

namespace vsd::cli {

struct Output {
  const char* flag;         // "--out"
  const std::string& path;  // empty: not asked for
  const char* extension;    // ".png"
  const char* format;       // "PNG", for the message
};

// Throws vsd::Error("--out x.jpg: ...") for a path whose extension is not the output's (any case;
// a path without one, such as /dev/stdout, is written as given), and when more than one output is
// "-" (standard output).
void check_outputs(std::initializer_list<Output> outputs);

}  // namespace vsd::cli
