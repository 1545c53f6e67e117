#pragma once
// Oracles of the libFuzzer targets (docs/robustness.md, "Fuzzing"): what must hold of an
// input a reader accepted, beyond not crashing. A violation prints the oracle's name and
// the failed condition on stderr and aborts, which libFuzzer reports as a finding
// ("deadly signal") with the input that caused it.
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string_view>

#include "fuzz_input.hpp"

namespace uavplan::fuzz {

[[noreturn]] inline void oracle_failed(const char* oracle, const char* what) {
  std::fprintf(stderr, "==uavplan-fuzz== ORACLE VIOLATED [%s]: %s\n", oracle, what);
  std::abort();
}

/// UAVPLAN_ORACLE("name", condition): aborts with both when the condition is false.
#define UAVPLAN_ORACLE(oracle, ...) ((__VA_ARGS__) ? void(0) : ::uavplan::fuzz::oracle_failed(oracle, #__VA_ARGS__))

inline bool same_bits(double a, double b) noexcept {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}
inline bool within(double a, double b, double tolerance) noexcept { return std::fabs(a - b) <= tolerance; }
inline bool finite_in(double v, double lo, double hi) noexcept { return std::isfinite(v) && v >= lo && v <= hi; }

/// UAVPLAN_FUZZ_VERBOSE=1 in the environment: say whether each reader accepted the input
/// (for checking by hand which inputs reach the oracles).
inline bool verbose() {
  static const bool on = std::getenv("UAVPLAN_FUZZ_VERBOSE") != nullptr;
  return on;
}

/// read(text) when the reader accepts the input; nullopt for an InputError (bad input,
/// the documented answer) or an input over max_input_bytes.
template <class Read>
auto accepted(const std::uint8_t* data, std::size_t size, Read read)
    -> std::optional<decltype(read(std::string_view{}))> {
  if (size > max_input_bytes) return std::nullopt;
  try {
    auto value = read(as_text(data, size));
    if (verbose()) std::fprintf(stderr, "==uavplan-fuzz== accepted\n");
    return value;
  } catch (const InputError& e) {
    if (verbose()) std::fprintf(stderr, "==uavplan-fuzz== refused: %s\n", e.what());
    return std::nullopt;
  }
}

/// read() of text the library wrote itself: refusing it is an oracle violation.
template <class Read>
auto reread(const char* oracle, Read read) -> decltype(read()) {
  try {
    return read();
  } catch (const InputError& e) {
    std::fprintf(stderr, "==uavplan-fuzz== %s\n", e.what());
    oracle_failed(oracle, "the reader refused what the writer wrote");
  }
}

}  // namespace uavplan::fuzz
