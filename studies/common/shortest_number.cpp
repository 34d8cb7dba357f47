#include "studies/common/shortest_number.h"

#include <cmath>
#include <cstdint>
#include <cstring>

#include <fmt/format.h>

namespace concord {

namespace {

constexpr char kPairs[] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";

int CountDigits(std::uint64_t v) {
  static constexpr std::uint64_t kPow10[] = {1ull,
                                             10ull,
                                             100ull,
                                             1000ull,
                                             10000ull,
                                             100000ull,
                                             1000000ull,
                                             10000000ull,
                                             100000000ull,
                                             1000000000ull,
                                             10000000000ull,
                                             100000000000ull,
                                             1000000000000ull,
                                             10000000000000ull,
                                             100000000000000ull,
                                             1000000000000000ull,
                                             10000000000000000ull,
                                             100000000000000000ull,
                                             1000000000000000000ull,
                                             10000000000000000000ull};
  // floor(log10(v)) within one from the bit length (1233 / 4096 ~ log10 2), then corrected.
  const int t = (64 - __builtin_clzll(v | 1)) * 1233 >> 12;
  return t + ((v | 1) >= kPow10[t] ? 1 : 0);  // 0 has one digit
}

// The last size digits of v ending at end, two at a time; size <= 8, v < 10^8 (32-bit
// arithmetic, a short dependency chain).
void WriteDigits8(std::uint32_t v, int size, char* end) {
  for (; size >= 2; size -= 2) {
    end -= 2;
    std::memcpy(end, kPairs + 2 * (v % 100), 2);
    v /= 100;
  }
  if (size == 1) end[-1] = static_cast<char>('0' + v);
}

// The size digits of v (exactly size of them) ending at end: eight at a time from the right.
void WriteDigits(std::uint64_t v, int size, char* end) {
  while (size > 8) {
    const auto low = static_cast<std::uint32_t>(v % 100000000u);
    v /= 100000000u;
    WriteDigits8(low % 10000u, 4, end);
    WriteDigits8(low / 10000u, 4, end - 4);
    end -= 8;
    size -= 8;
  }
  WriteDigits8(static_cast<std::uint32_t>(v), size, end);
}

}  // namespace

// fmt 9's write(out, double) with empty specs: float_format::general, precision 0, so the
// exponent notation outside [-4, 16); tests/studies/test_shortest_number.cpp holds the two
// forms equal.
char* WriteShortest(double v, char* out) {
  if (std::signbit(v)) {
    *out++ = '-';
    v = -v;
  }
  if (!std::isfinite(v)) {
    std::memcpy(out, std::isnan(v) ? "nan" : "inf", 3);
    return out + 3;
  }
  const auto dec = fmt::detail::dragonbox::to_decimal(v);
  const std::uint64_t sig = dec.significand;
  const int size = CountDigits(sig);
  const int lead = dec.exponent + size - 1;  // decimal exponent of the leading digit
  if (lead < -4 || lead >= 16) {
    // d[.ddd]e±XX
    WriteDigits(sig, size, out + size + 1);
    out[0] = out[1];
    if (size > 1) {
      out[1] = '.';
      out += size + 1;
    } else {
      out += 1;
    }
    *out++ = 'e';
    int e = lead;
    *out++ = e < 0 ? '-' : '+';
    if (e < 0) e = -e;
    if (e >= 100) {
      if (e >= 1000) *out++ = static_cast<char>('0' + e / 1000);
      *out++ = static_cast<char>('0' + e / 100 % 10);
      e %= 100;
    }
    std::memcpy(out, kPairs + 2 * e, 2);
    return out + 2;
  }
  if (dec.exponent >= 0) {  // 1234e2 -> 123400
    WriteDigits(sig, size, out + size);
    out += size;
    std::memset(out, '0', static_cast<std::size_t>(dec.exponent));
    return out + dec.exponent;
  }
  const int whole = dec.exponent + size;  // digits before the point
  if (whole > 0) {                         // 1234e-2 -> 12.34
    WriteDigits(sig, size, out + size + 1);
    for (int k = 0; k < whole; ++k) out[k] = out[k + 1];  // a few digits: no call to memmove
    out[whole] = '.';
    return out + size + 1;
  }
  // 1234e-6 -> 0.001234
  out[0] = '0';
  out[1] = '.';
  std::memset(out + 2, '0', static_cast<std::size_t>(-whole));
  out += 2 - whole;
  WriteDigits(sig, size, out + size);
  return out + size;
}

}  // namespace concord
