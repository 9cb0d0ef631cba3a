# Sourced (`. scripts/env.sh`): the environment for building and running with the `lm`
# feature against the libtorch of the project venv (set up by scripts/setup_libtorch.sh).
_roblm_root="$(cd "$(dirname "${BASH_SOURCE[0]:-$0}")/.." && pwd)"
export VIRTUAL_ENV="$_roblm_root/.venv"
export PATH="$VIRTUAL_ENV/bin:$PATH"
# torch-sys finds libtorch through the venv's `python` and `import torch`.
export LIBTORCH_USE_PYTORCH=1
_roblm_site="$("$VIRTUAL_ENV/bin/python" -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])' 2>/dev/null || true)"
if [ -n "$_roblm_site" ]; then
    # libtorch itself; its own RUNPATH finds the CUDA runtime libraries beside it.
    export LD_LIBRARY_PATH="$_roblm_site/torch/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
fi
unset _roblm_root _roblm_site
