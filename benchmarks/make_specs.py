"""Write the generated frame and lattice specs into specs/.

    python benchmarks/make_specs.py            # frame_9x10, lattice_boom_99, lattice_boom_999
    python benchmarks/make_specs.py --bays 1111 --out /tmp   # a 9,999-member boom

The spec language has no loops; large regular structures are generated as
ordinary spec files (readable, diffable, no new syntax for the loader or the
validator to get wrong).  See ``structures.py`` for the geometry.
"""
from __future__ import annotations

import argparse
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).parent))
import structures  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parent.parent


def write(structure, out, port=None):
    path = pathlib.Path(out) / f"{structure['name']}.yaml"
    path.write_text(structures.to_yaml(structure, port=port))
    return path


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bays", type=int, action="append", help="lattice bays (9 members each)")
    ap.add_argument("--out", default=str(ROOT / "specs"))
    args = ap.parse_args(argv)
    if args.bays:
        for b in args.bays:
            print(write(structures.lattice_boom(b), args.out, port=(f"n{b}_0", "uz")))
        return 0
    print(write(structures.plane_frame(), args.out, port=("n9_10", "ux")))
    for b in (11, 111):
        print(write(structures.lattice_boom(b), args.out, port=(f"n{b}_0", "uz")))
    return 0


if __name__ == "__main__":
    sys.exit(main())
