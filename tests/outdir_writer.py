"""A process that writes two dossiers in turn as one directory, without end, for
tests/test_outdir.py to kill at random moments.

``python outdir_writer.py DOSSIERS.pickle OUT exchange|rename``: DOSSIERS is a
pickled list of two ``{relative path: bytes}``; ``rename`` disables the
one-call exchange (the fallback of systems without ``renameat2``). Prints
``go`` once imported.
"""

from __future__ import annotations

import pickle
import sys
from pathlib import Path

from aebcheck import outdir


def main(dossiers: str, out: str, swap: str) -> None:
    sets = pickle.loads(Path(dossiers).read_bytes())
    if swap == "rename":
        outdir._exchange = lambda a, b: False
    print("go", flush=True)
    k = 0
    while True:
        outdir.replace_directory(out, sets[k % 2], lambda rel: True)
        k += 1


if __name__ == "__main__":
    main(*sys.argv[1:4])
