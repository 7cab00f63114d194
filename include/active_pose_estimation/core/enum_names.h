// Reading the package's small enums from their names (configuration keys, node parameters,
// command-line options): one loop and one message for all of them.
#pragma once

#include <initializer_list>
#include <stdexcept>
#include <string>

namespace ape {

// The value of `all` whose name, toString(value), is `name`; otherwise std::invalid_argument
// "unknown <what> '<name>' (<the names of all, in order>)". The message lists toString's
// names, so it names exactly what is accepted.
template <class E>
E enumFromName(const std::string& name, std::initializer_list<E> all, const char* what) {
  std::string names;
  for (E e : all) {
    if (name == toString(e)) return e;
    names += (names.empty() ? "" : ", ") + std::string(toString(e));
  }
  throw std::invalid_argument(std::string("unknown ") + what + " '" + name + "' (" + names + ")");
}

}  // namespace ape
