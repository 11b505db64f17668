#pragma once
/// toml++ as this project includes it (every TOML reader includes this header, not toml++'s).
///
/// toml++'s internal assertions are off everywhere, as they are in the Debian library the
/// release programs link (compiled with NDEBUG, where GCC turns them into no-ops). The
/// sanitized and fuzzing builds compile the parser from its headers instead (firmware/
/// CMakeLists.txt, excavator_tomlplusplus) and must test the parser the programs run, rather
/// than stop at an assertion the shipped library does not make: toml++ 3.3 asserts on a table
/// header whose first character cannot start a key (`[/]`), which the library reports as a
/// syntax error (docs/RELIABILITY.md, "Fuzzing").
#ifndef TOML_ASSERT
#define TOML_ASSERT(expr) static_cast<void>(0)  // NOLINT(cppcoreguidelines-macro-usage): toml++'s own hook
#endif
#include <toml++/toml.h>
