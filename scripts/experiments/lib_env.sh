# Sourced by every experiment driver: the kernels every run uses, whatever machine it runs on, so
# that a run made or resumed on another kind of machine stays bit-identical (docs/architecture.md,
# "Reproducibility"). OpenBLAS's Haswell kernel (Intel "Haswell", AMD "Zen" and the AVX-512 EPYC
# all run it), and oneDNN (libtorch's convolutions: the Sokoban and CraftEnv networks) at its
# AVX2 kernels: on an AVX-512 machine it takes others, whose results differ in the last bits.
# Programs built since fa7b7de cap oneDNN themselves; the pinned older ones need the variable.
export OPENBLAS_CORETYPE=${OPENBLAS_CORETYPE:-Haswell}
export ONEDNN_MAX_CPU_ISA=${ONEDNN_MAX_CPU_ISA:-AVX2}
