#pragma once
// The value of a numeric option, read strictly: the whole argument must be the number,
// so that "2x" or "1e" is refused rather than read as 2 or 1.
#include <string_view>

namespace gcm::cli {

/// The value of `option`, a whole number (int) or a decimal (double) in [low, high]
/// (NaN is never in range). `expected` says what is allowed, for the message. Throws
/// UsageError "OPTION: expected EXPECTED, got 'TEXT'".
template <typename Number>
Number parse_number(std::string_view option, std::string_view text, Number low, Number high,
                    std::string_view expected);

extern template int parse_number<int>(std::string_view, std::string_view, int, int,
                                      std::string_view);
extern template double parse_number<double>(std::string_view, std::string_view, double, double,
                                            std::string_view);

}  // namespace gcm::cli
