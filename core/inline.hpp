#pragma once
// Forces inlining of the per-pair laws into the kernel loops: a loop that
// calls an out-of-line function cannot be vectorised.
#define AEDEM_INLINE [[gnu::always_inline]] inline
// The same for a lambda in a vectorised loop (placed after its parameter list).
#define AEDEM_INLINE_LAMBDA __attribute__((always_inline))
