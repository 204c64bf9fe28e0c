// The BLAS kernels a cavopt process runs, pinned so that its answers do not
// depend on the CPU model (issue 13).
//
// OpenBLAS picks its kernels for the CPU when it is loaded: Haswell's (AVX2,
// FMA) on AMD Zen and Intel client cores, SkylakeX's (AVX-512) on Intel
// Xeons. Their rounding differs, MUMPS's dense steps inherit it, and on the
// CAV problem's rugged heat-limited cases that alone picks other optima:
// forced to SkylakeX's kernels on this machine (OPENBLAS_CORETYPE), the
// thesis study chose other optima in 8 of its 31 cases (Q_max = 1600
// MJ/m^2: J = 0.0175 against 0.00543), the numbers issue 13 reports from
// an Intel machine against docs/results.md's from an AMD one.
//
// So a cavopt process runs Haswell's kernels wherever the CPU has AVX2 and
// FMA (every x86-64 server and desktop since 2013-2015): OpenBLAS reads
// OPENBLAS_CORETYPE only when it is loaded, so the process sets it and
// re-executes itself once. With Debian 12's packages, the numerical code
// is then the same on every such machine. The process also re-executes
// when OPENBLAS_NUM_THREADS is not set, with 1 (OpenBLAS's threads would
// spin at every start). CAVOPT_BLAS_KERNEL=auto leaves
// OpenBLAS its own choice; CAVOPT_BLAS_KERNEL=<name> pins another kernel.
#pragma once

namespace cavopt {

/// Call first in main. Returns only if the process already runs the pinned
/// kernel, or pins none (not OpenBLAS, not x86-64, no AVX2/FMA, `auto`, or
/// the re-execution failed, which is said on stderr).
void PinBlasKernel(char** argv);

/// The kernel OpenBLAS runs ("Haswell"), or "" if the BLAS is not OpenBLAS.
const char* BlasKernelName();

}  // namespace cavopt
