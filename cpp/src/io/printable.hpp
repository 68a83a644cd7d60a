#pragma once
// Text from a user's file made safe to print in one error line (issue 30): a header or a
// key holding terminal escapes was echoed raw to the controller's terminal, and a 100 KB
// value was echoed whole.
#include <cstddef>
#include <string>

namespace weldcpp {

// `s` with every byte that is not printable text escaped: control characters (C0, DEL,
// and C1 and the bidirectional-text controls when UTF-8 encoded) as \xNN or \uNNNN, and
// bytes that are not valid UTF-8 as \xNN. Valid UTF-8 text (a name in German or Chinese)
// is kept. A backslash is kept as is, so that escaping twice changes nothing.
std::string escape_controls(const std::string& s);

// escape_controls(s), cut to about `max_bytes` bytes (on a character boundary) and ended
// with "... (N bytes)" when it was longer: a value quoted in a message.
std::string printable(const std::string& s, std::size_t max_bytes = 60);

}  // namespace weldcpp
