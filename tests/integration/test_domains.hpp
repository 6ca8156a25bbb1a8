#pragma once
// This test executable's DDS domains: the range that tests/domains.sh gives it from
// tests/domains.txt, passed by tests/CMakeLists.txt as compile definitions. Each test case takes an
// index of its own, so that ctest -j can run any two test cases, of any executables, at once.

#include <stdexcept>

namespace ilm::test {

inline constexpr int kDomainCount = ILM_TEST_DOMAIN_COUNT;

/// The `index`-th domain of this executable's range. An index past the range is a compile error
/// where the domain is a constant (it throws otherwise): raise the count in tests/domains.txt.
constexpr int domain(int index) {
  if (index < 0 || index >= kDomainCount)
    throw std::out_of_range("test::domain: index past this executable's range (tests/domains.txt)");
  return ILM_TEST_DOMAIN_FIRST + index;
}

}  // namespace ilm::test
