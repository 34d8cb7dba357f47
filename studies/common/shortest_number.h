// A double in fmt's "{}" form, the form of every number in trajectory.csv: the shortest digits
// that read back to the same double (Dragonbox), in fixed notation when the leading digit's
// decimal exponent is in [-4, 16), otherwise d[.ddd]e±XX; "nan", "inf" and a sign for negative
// values and -0. Written straight into a char buffer: no iterator, no allocation.
#pragma once

namespace concord {

// At most this many characters are written for one number.
inline constexpr int kShortestMaxChars = 25;

// Writes v at out and returns the end.
char* WriteShortest(double v, char* out);

}  // namespace concord
