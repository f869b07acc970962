// libFuzzer targets share this: the third-party parsers are compiled into the
// target (their implementations in this translation unit), so that they are
// instrumented too; and only tryon::Error may leave a parser. Anything else
// (another exception, a crash, a sanitizer report) is a finding.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "tryon/error.hpp"

template <class F>
int fuzz_one(const std::uint8_t* data, std::size_t size, F&& parse) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  try {
    parse(input);
  } catch (const tryon::Error&) {
    // A clear, typed error: the expected outcome for bad input.
  }
  return 0;
}
