// Error reporting shared by every checked constructor (docs/design.md, "Bad input"): one exception type,
// std::invalid_argument, with a message that names the function, the problem and the value.
#pragma once

#include <initializer_list>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>

namespace kinema::detail {

// One argument of a message, written as text where it is passed, as std::ostream writes it with
// precision 17 (numbers as %.17g, bool as 0 or 1, a char as itself). The messages are built from
// a few hundred distinct argument lists (a string literal of each length is a type of its own).
// Streaming each list's arguments directly made every list resolve `operator<<` against all the
// overloads in scope (the standard library's, Eigen's, Ceres's, GoogleTest's), which GCC does
// slowly: 3-6% of the compile time of a test program. Here the stream operators are instantiated
// once, in the constructors below; other types (a ceres::Jet, an enum with its own operator<<)
// are streamed by the last one.
class MessagePart {
 public:
  MessagePart(const char* text) : text_(text) {}
  MessagePart(const std::string& text) : text_(text) {}
  MessagePart(std::string_view text) : text_(text) {}
  MessagePart(char c) : text_(1, c) {}
  MessagePart(signed char c) : text_(1, static_cast<char>(c)) {}
  MessagePart(unsigned char c) : text_(1, static_cast<char>(c)) {}
  MessagePart(bool b) : text_(b ? "1" : "0") {}
  MessagePart(int v) : text_(std::to_string(v)) {}
  MessagePart(long v) : text_(std::to_string(v)) {}
  MessagePart(long long v) : text_(std::to_string(v)) {}
  MessagePart(unsigned v) : text_(std::to_string(v)) {}
  MessagePart(unsigned long v) : text_(std::to_string(v)) {}
  MessagePart(unsigned long long v) : text_(std::to_string(v)) {}
  MessagePart(short v) : text_(std::to_string(v)) {}
  MessagePart(unsigned short v) : text_(std::to_string(v)) {}
  MessagePart(float v) : text_(streamed(v)) {}
  MessagePart(double v) : text_(streamed(v)) {}
  MessagePart(long double v) : text_(streamed(v)) {}
  template <class T,
            std::enable_if_t<!std::is_arithmetic_v<T> && !std::is_convertible_v<const T&, std::string_view>, int> = 0>
  MessagePart(const T& value) : text_(streamed(value)) {}

  const std::string& text() const { return text_; }

 private:
  template <class T>
  static std::string streamed(const T& value) {
    std::ostringstream os;
    os.precision(17);
    os << value;
    return os.str();
  }

  std::string text_;
};

inline std::string join_message(std::initializer_list<MessagePart> parts) {
  std::string out;
  for (const MessagePart& part : parts) out += part.text();
  return out;
}

template <class... Parts>
std::string concat(const Parts&... parts) {
  return join_message({MessagePart(parts)...});
}

template <class... Parts>
[[noreturn]] void fail(const Parts&... parts) {
  throw std::invalid_argument(concat(parts...));
}

}  // namespace kinema::detail
