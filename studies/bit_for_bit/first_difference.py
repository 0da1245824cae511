"""Where two reproductions of the same code and seeds part: the first trial of each run whose
log differs, and the columns that differ there.

    python studies/bit_for_bit/first_difference.py REPRODUCTION_A REPRODUCTION_B [RUN_PREFIX]

e.g. the `paper` profile's SE1a with numpy's AVX-512 paths on (A) and off (B):

    ilgm reproduce --seeds 10 --only se1a --out /tmp/a
    NPY_DISABLE_CPU_FEATURES="X86_V4 AVX512_ICL" ilgm reproduce --seeds 10 --only se1a --out /tmp/b
    python studies/bit_for_bit/first_difference.py /tmp/a /tmp/b se1a
"""

import glob
import math
import sys
from pathlib import Path

import pyarrow as pa
import pyarrow.parquet as pq


def log(folder: Path) -> dict:
    files = sorted(glob.glob(str(folder / "log" / "train-*.parquet")))
    return pa.concat_tables([pq.read_table(f) for f in files]).to_pydict()


def same(a, b) -> bool:
    nan = isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b)
    return a == b or nan


a_root, b_root = Path(sys.argv[1]), Path(sys.argv[2])
prefix = sys.argv[3] if len(sys.argv) > 3 else ""
for run in sorted(p.name for p in (a_root / "runs").iterdir() if p.name.startswith(prefix)):
    a, b = log(a_root / "runs" / run), log(b_root / "runs" / run)
    first = "none: the logs are equal"
    for i in range(min(len(a["trial"]), len(b["trial"]))):
        cols = [c for c in a if c in b and not same(a[c][i], b[c][i])]
        if cols:
            first = f"trial {i}: {', '.join(cols[:8])}"
            break
    print(f"{run}: {first}")
