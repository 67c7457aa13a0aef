// Process-wide settings applied at the start of every seer program (the CLI, tests, benchmarks).
#pragma once

namespace seer {

// Keeps glibc from returning large freed blocks to the OS. Torch allocates its temporaries
// (activations of a 16k-row batch are 16 MB) with malloc; by default glibc maps such blocks
// fresh and unmaps them on free, or trims the heap, so every batch pays page faults (≈12 µs per
// 4 KiB page here: 50 ms per 16 MB block). Raising the mmap threshold to its maximum (32 MiB) and
// the trim threshold to 1 GiB keeps those blocks in the heap for reuse (performance.md).
//
// Caps oneDNN, which runs libtorch's convolutions (the Sokoban and CraftEnv networks), at its
// AVX2 kernels unless ONEDNN_MAX_CPU_ISA is already set: on an AVX-512 CPU it would take others,
// whose last bits differ, and a run would not reproduce on the AVX2 machines that made the
// committed results (docs/architecture.md, "Reproducibility"). Its convolutions here are tiny
// (3×3 over a 7×7 board), so the cap costs nothing measurable. Must run before the first one.
void ConfigureProcess();

}  // namespace seer
