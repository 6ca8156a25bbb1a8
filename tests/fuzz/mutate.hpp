#pragma once
// Mutations shared by the text fuzzers: byte-level damage (truncation, flipped, inserted, deleted
// and repeated bytes) and the value spellings that break parsers and range checks (huge, tiny,
// negative zero, NaN and infinity in the spellings JSON and YAML readers know, integers past 64 bits).

#include <random>
#include <string>
#include <vector>

namespace ilm::fuzz {

inline std::size_t pick(std::mt19937& rng, std::size_t n) {
  return n == 0 ? 0 : std::uniform_int_distribution<std::size_t>(0, n - 1)(rng);
}

template <class T>
const T& pick_from(std::mt19937& rng, const std::vector<T>& items) {
  return items[pick(rng, items.size())];
}

inline bool chance(std::mt19937& rng, double p) {
  return std::bernoulli_distribution(p)(rng);
}

/// Number spellings at the edges of every range check and of double itself.
inline const std::vector<std::string>& extreme_numbers() {
  static const std::vector<std::string> numbers = {"0",
                                                   "-0",
                                                   "-0.0",
                                                   "1e308",
                                                   "-1e308",
                                                   "1.7976931348623157e308",
                                                   "1e309",
                                                   "-1e999",
                                                   "5e-324",
                                                   "1e-320",
                                                   "NaN",
                                                   "nan",
                                                   ".nan",
                                                   ".NaN",
                                                   "inf",
                                                   "-inf",
                                                   ".inf",
                                                   "-.inf",
                                                   "Infinity",
                                                   "-Infinity",
                                                   "1e",
                                                   "0x10",
                                                   "1_000",
                                                   "+1",
                                                   "-1",
                                                   "2147483648",
                                                   "-2147483649",
                                                   "4294967296",
                                                   "9223372036854775807",
                                                   "9223372036854775808",
                                                   "-9223372036854775809",
                                                   "18446744073709551616",
                                                   "1e19",
                                                   "123456789012345678901234567890",
                                                   "0.1e-99999"};
  return numbers;
}

/// Damages `text` at byte level in one of several ways.
inline void mutate_bytes(std::mt19937& rng, std::string& text) {
  switch (pick(rng, 7)) {
    case 0:  // truncated (a line cut by a full disk, a file cut mid-write)
      text.resize(pick(rng, text.size() + 1));
      break;
    case 1:  // a few flipped bits
      for (std::size_t k = 0, n = 1 + pick(rng, 4); k < n && !text.empty(); ++k)
        text[pick(rng, text.size())] ^= static_cast<char>(1u << pick(rng, 8));
      break;
    case 2: {  // random bytes inserted, NUL and high bytes included
      std::string bytes(1 + pick(rng, 8), '\0');
      for (char& c : bytes) c = static_cast<char>(pick(rng, 256));
      text.insert(pick(rng, text.size() + 1), bytes);
      break;
    }
    case 3: {  // a range deleted
      const std::size_t at = pick(rng, text.size() + 1);
      text.erase(at, pick(rng, text.size() - at + 1));
      break;
    }
    case 4: {  // a range repeated
      const std::size_t at = pick(rng, text.size() + 1);
      const std::string piece = text.substr(at, pick(rng, 64));
      text.insert(at, piece);
      break;
    }
    case 5: {  // a structural character inserted where it does not belong
      static const std::string structural = "{}[]:,\"'\\#&*!|>-?%@`\t\n";
      text.insert(pick(rng, text.size() + 1), 1, structural[pick(rng, structural.size())]);
      break;
    }
    default: {  // a run of digits replaced by an extreme spelling
      const std::size_t digit = text.find_first_of("0123456789", pick(rng, text.size() + 1));
      if (digit == std::string::npos) break;
      const std::size_t end = text.find_first_not_of("0123456789.eE+-", digit);
      text.replace(digit, (end == std::string::npos ? text.size() : end) - digit,
                   pick_from(rng, extreme_numbers()));
    }
  }
}

}  // namespace ilm::fuzz
