#!/usr/bin/env python3
"""Which way the chains that pass the broken walls go (docs/claims.md, broken walls).

The scene (pipelines/scenes/broken-walls.toml) has wall 0 on y = 0 from x = -20 to 4 and wall 1
on y = 6 from x = -4 to 20, with open far ends. The paper's maze route is round wall 0's right
end and then wall 1's left end, through the 8 cm offset between them. A chain can also go round
a far end: left of wall 0 (x < -20, nothing above it) or right of wall 1 (x > 20). Passage in
the analysis is the whole chain behind every wall's line (`events/chain_crossed_wall`, no span
condition), so it counts both. For each design this splits the runs that passed by the centre
bot's x when the whole chain first got behind wall 1's line: through the offset (-16 < x < 8),
round wall 1's far end (x >= 8) or round wall 0's far end (x <= -16).
Usage: broken_walls_routes.py runs/broken-walls
"""
import glob
import sys
import tomllib

import h5py
import numpy as np

for path in sorted(glob.glob(f"{sys.argv[1]}/point-*.h5")):
    with h5py.File(path, "r") as f:
        lb = tomllib.loads(f.attrs["scene_text"])["linkbot"][0]
        t = f["time"][:]
        chain = f["events/chain_crossed_wall"][:, 0, :]
        centre = f["centre/value"][:, :, 0, :2]
        ok = f["runs/status"][:] == 0
        n = int(ok.sum())
        passed = np.nonzero(ok & (chain >= 0).all(axis=1))[0]
        xs = np.array(
            [centre[r, min(int(np.searchsorted(t, chain[r, 1])), len(t) - 1), 0] for r in passed]
        )
        offset = int(((xs > -16) & (xs < 8)).sum())
        far1 = int((xs >= 8).sum())
        far0 = int((xs <= -16).sum())
        print(
            f"theta_c = {lb['theta_c']:>3}, alpha_s = {lb['alpha_s']:>3}: {n} runs, passed "
            f"{len(xs) / n:.3f}: through the offset {offset / n:.3f}, round wall 1's far end "
            f"{far1 / n:.3f}, round wall 0's far end {far0 / n:.3f}"
        )
