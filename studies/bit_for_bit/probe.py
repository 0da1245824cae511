"""Which numpy functions round differently on a host's AVX-512 paths? (docs/reproduction.md,
"Bit for bit: on which machines")

    python studies/bit_for_bit/probe.py > /tmp/on.txt
    NPY_DISABLE_CPU_FEATURES="X86_V4 AVX512_ICL" python studies/bit_for_bit/probe.py > /tmp/off.txt
    paste /tmp/on.txt /tmp/off.txt

Each line: a float64 function of numpy on 100,000 fixed inputs and the digest of its output's
bytes; a function whose digest differs between the two runs rounds otherwise on the paths
the variable turns off.
"""

import hashlib

import numpy as np

rng = np.random.default_rng(0)
x = rng.uniform(-np.pi, np.pi, 100_000)
y = rng.uniform(-1.0, 1.0, 100_000)
FUNCTIONS = {
    "sin": lambda: np.sin(x),
    "cos": lambda: np.cos(x),
    "arctan2": lambda: np.arctan2(y, x),
    "exp": lambda: np.exp(y),
    "log": lambda: np.log(np.abs(y) + 1e-3),
    "arccos": lambda: np.arccos(y),
    "sqrt": lambda: np.sqrt(np.abs(y)),
}
for name, f in FUNCTIONS.items():
    print(name, hashlib.sha256(f().tobytes()).hexdigest()[:12])
