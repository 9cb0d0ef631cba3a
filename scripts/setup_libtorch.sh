#!/usr/bin/env bash
# Installs PyTorch 2.13.0 (the libtorch that `tch` 0.26 builds against) into the
# project venv `.venv`, idempotently.
#
# The PyPI wheel is built with CUDA 13; its libraries name the CUDA runtime libraries
# they link (DT_NEEDED), so those must be present even on a CPU-only machine, both for
# `import torch` and for linking `tch`. We install torch without its dependency tree
# (which also pulls triton, the CUDA toolkit meta-package and Python CUDA bindings) and
# add only the libraries its shared objects load, plus the small pure-Python packages
# `import torch` needs.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/setup_venv.sh"
py="$root/.venv/bin/python"

torch_version="2.13.0"
# The libraries named by libtorch_cpu.so, libtorch_cuda.so and libc10_cuda.so, and
# what those load in turn (cusparse -> nvjitlink, cudnn -> cublas).
cuda_libs=(
    nvidia-cublas==13.1.1.3
    nvidia-cuda-cupti==13.0.85
    nvidia-cuda-nvrtc==13.0.88
    nvidia-cuda-runtime==13.0.96
    nvidia-cudnn-cu13==9.20.0.48
    nvidia-cufft==12.0.0.61
    nvidia-cufile==1.15.1.6
    nvidia-curand==10.4.0.35
    nvidia-cusparse==12.6.3.3
    nvidia-cusparselt-cu13==0.8.1
    nvidia-nccl-cu13==2.29.7
    nvidia-nvjitlink==13.5.79
    nvidia-nvshmem-cu13==3.4.5
)
# Pure-Python packages `import torch` needs.
python_deps=(
    "filelock"
    "fsspec>=0.8.5"
    "jinja2"
    "networkx>=2.5.1"
    "setuptools>=77.0.3"
    "sympy>=1.13.3"
    "typing-extensions>=4.10.0"
)

if "$py" - "$torch_version" <<'PY' 2>/dev/null; then
import sys
import torch
sys.exit(0 if torch.__version__.split("+")[0] == sys.argv[1] else 1)
PY
    exit 0
fi
echo "setup_libtorch: installing torch==$torch_version and its CUDA runtime libraries into .venv" >&2
# --no-cache-dir: the wheels are 3.5 GB; a cached copy would double what they take on disk.
"$py" -m pip install --quiet --no-cache-dir --no-deps "torch==$torch_version" "${cuda_libs[@]}"
"$py" -m pip install --quiet "${python_deps[@]}"
"$py" -c "import torch; print('setup_libtorch: torch', torch.__version__, 'at', torch.__file__)" >&2
