#pragma once
// CMASIM_VECTOR_CLONES: compile a pixel loop twice, for AVX2 and for the baseline (SSE2), and
// pick one at load time by the CPU (GCC's target_clones, through an ELF ifunc). Both do the same
// IEEE operations in the same order on each pixel, only more pixels at once: every operation is
// exactly rounded, and AVX2 does not enable FMA (which would contract a * b + c), so the results
// are the same bit for bit on any x86-64. Elsewhere it is nothing; -DCMASIM_VECTOR_CLONES= (empty)
// builds the baseline alone, e.g. to compare the two.
#ifndef CMASIM_VECTOR_CLONES
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__ELF__)
#define CMASIM_VECTOR_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define CMASIM_VECTOR_CLONES
#endif
#endif
