#pragma once
/// The checks a user's configuration text passes before the TOML parser sees it.
///
/// Why before: toml++ (3.3) reaches an unreachable program point (undefined behaviour) on a
/// non-ASCII character where it expects whitespace (in a key, after a value, and after some
/// malformed values even where a string seemed to start), and recurses without bound on a
/// table header with thousands of dotted keys (a 200 kB `[a.a.a.…]` overflows the stack). So
/// non-ASCII characters are allowed in comments only (every key and value of the
/// configuration is ASCII), control characters nowhere (as TOML says), and a file that breaks
/// a limit is refused with its line and column, before anything of it is allocated or parsed.
/// Every limit is far above what a file for config/default.toml needs (its longest key has 5
/// parts, its deepest array 1 level, and it has about 150 keys).
///
/// Start-up code: O(size of the text), no allocation unless it fails.
#include <cstddef>
#include <string_view>

namespace excavator::config {

/// A configuration file is at most 1 MiB.
inline constexpr std::size_t kMaxConfigFileBytes = std::size_t{1} << 20U;
/// At most 16 parts in one dotted key (`a.b.c` has 3), in a table header or before `=`.
inline constexpr std::size_t kMaxDottedKeyParts = 16;
/// At most 16 brackets and braces open at once (`[[x]]` is 2, `a = [[1], [2]]` is 2).
inline constexpr std::size_t kMaxNestingDepth = 16;
/// At most 4096 key/value pairs and table headers in one file.
inline constexpr std::size_t kMaxKeyDefinitions = 4096;

/// Throws ConfigError ("SOURCE:LINE:COLUMN: …", or "SOURCE: …" for the size) when `text` is
/// larger than kMaxConfigFileBytes, is not valid UTF-8 (overlong forms, surrogates and code
/// points above U+10FFFF included), has a control character other than tab, line feed and
/// carriage return, a non-ASCII character outside a comment, or breaks kMaxDottedKeyParts,
/// kMaxNestingDepth or kMaxKeyDefinitions. It does not check the TOML grammar itself: the
/// parser does that afterwards. Columns count characters.
void check_config_text_limits(std::string_view text, std::string_view source);

}  // namespace excavator::config
