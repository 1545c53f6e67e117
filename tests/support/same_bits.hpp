#pragma once
// Bit-for-bit equality of two doubles, as the exactness tests need it: a lazily built grid
// must hold the very doubles of the grid built whole, -0 against +0 and NaN included.
#include <bit>
#include <cstdint>

namespace uavplan::test_support {

inline bool same_bits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

}  // namespace uavplan::test_support
