// Where the library's long-running functions (the oracle pipeline, sweeps) send their one-line
// progress messages. The library never prints: the CLI passes a sink that prints, a Python caller or
// an MPI rank one that logs or drops them; an empty sink drops them.
#ifndef THOR_CORE_MESSAGES_H_
#define THOR_CORE_MESSAGES_H_

#include <functional>
#include <string>

namespace thor {

using MessageSink = std::function<void(const std::string& line)>;

inline void Say(const MessageSink& sink, const std::string& line) {
  if (sink) sink(line);
}

}  // namespace thor

#endif  // THOR_CORE_MESSAGES_H_
