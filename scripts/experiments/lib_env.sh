# Sourced by every experiment driver: the kernels every run uses, whatever machine it runs on, so
# that a run made or resumed on another kind of machine stays bit-identical (docs/architecture.md,
# "Reproducibility"). OpenBLAS's Haswell kernel (Intel "Haswell", AMD "Zen" and the AVX-512 EPYC
# all run it), and oneDNN (libtorch's convolutions: the Sokoban and CraftEnv networks) at its
# AVX2 kernels: on an AVX-512 machine it takes others, whose results differ in the last bits.
# Programs built since fa7b7de cap oneDNN themselves; the pinned older ones need the variable.
export OPENBLAS_CORETYPE=${OPENBLAS_CORETYPE:-Haswell}
export ONEDNN_MAX_CPU_ISA=${ONEDNN_MAX_CPU_ISA:-AVX2}

# start_driver LOCKFILE: one driver of a kind at a time (an flock held on fd 9 for the driver's
# life; a second one exits at once), then the runs that a kept machine still holds from an
# earlier session come back first (keeper.sh restore unpacks carry/ where a run's own folder
# lacks its newest checkpoint).
start_driver() {
  mkdir -p "$(dirname "$1")"
  exec 9> "$1"
  flock -n 9 || { echo "$(basename "$0"): another driver is running ($1)" >&2; exit 1; }
  bash scripts/experiments/keeper.sh restore
}
