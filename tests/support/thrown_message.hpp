#pragma once
// What a refusal says: the message of the exception of type E that `call` throws, or `none` when
// it throws nothing. The tests compare refusals by their text (file and line, topic and field);
// an exception of another type propagates and fails the test.

#include <exception>
#include <string>
#include <utility>

namespace cort::testing {

template <class E = std::exception, class F>
std::string thrownMessage(F&& call, std::string none = "") {
  try {
    std::forward<F>(call)();
  } catch (const E& e) {
    return e.what();
  }
  return none;
}

}  // namespace cort::testing
