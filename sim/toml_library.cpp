// toml++'s implementation, compiled into servopneu_sim once (TOML_HEADER_ONLY=0 everywhere,
// TOML_IMPLEMENTATION only here: the library's documented single translation unit mode)
// instead of loaded from Debian's libtomlplusplus.so at every start: the shared library
// pulled in libstdc++.so by itself and cost a short `servopneu run` some 0.7 ms of dynamic
// loading and relocation (docs/twin.md, whole process). The same Debian headers, version
// and parser; no copy of its sources in this tree.
#define TOML_IMPLEMENTATION
#include <toml++/toml.h>
