#!/usr/bin/env python3
"""Example (c): summarize a campaign's campaign.csv with numpy.

    build/hybridnav sweep scenarios/paper/example3.yaml --mode kinematic --set 'snapshots.times_s=[]' \
        --set timing.duration_s=20 --set controller.mu=0.01,0.05 --runs 10 --seed 7 --out /tmp/campaign
    PYTHONPATH=build/python python3 examples/python/c_campaign_summary.py /tmp/campaign

Reads CAMPAIGN/campaign.csv (one row per run, docs/campaigns.md), groups the runs by cell and
prints, per cell, the swept values, the success rate and the median and minimum of the least pair
distance and of the time to converge. Writes the same table to CAMPAIGN/cell_summary.csv.
"""
import argparse
import csv
import pathlib

import numpy as np


def read_campaign(path):
    """campaign.csv as {column: numpy array}: numbers as float (empty cells NaN), the rest as str."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise SystemExit(f"{path}: no runs")
    table = {}
    for column in rows[0]:
        values = [r[column] for r in rows]
        try:
            table[column] = np.array([float(v) if v != "" else np.nan for v in values])
        except ValueError:
            table[column] = np.array(values)
    return table


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("campaign", help="a campaign folder (with campaign.csv)")
    args = parser.parse_args()
    folder = pathlib.Path(args.campaign)
    if not (folder / "campaign.csv").is_file():
        raise SystemExit(f"{folder}: no campaign.csv here (hybridnav sweep or hybridnav merge writes it)")
    t = read_campaign(folder / "campaign.csv")

    # The swept keys are the columns between `replicate` and `seed`.
    names = list(t)
    swept = names[names.index("replicate") + 1 : names.index("seed")]
    success = t["success"] == "true" if t["success"].dtype.kind == "U" else t["success"] == 1
    header = ["cell", *swept, "runs", "success_rate", "median_min_pair_distance_m", "min_min_pair_distance_m",
              "median_time_to_converge_s"]
    lines = []
    for cell in np.unique(t["cell"]):
        rows = t["cell"] == cell
        dist = t["min_pair_distance_m"][rows]
        conv = t["time_to_converge_s"][rows]
        first = np.flatnonzero(rows)[0]
        lines.append([int(cell), *[t[k][first] for k in swept], int(rows.sum()), success[rows].mean(),
                      np.nanmedian(dist), np.nanmin(dist),
                      np.nanmedian(conv) if np.any(~np.isnan(conv)) else np.nan])
    with open(folder / "cell_summary.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        w.writerows(lines)
    widths = [max(len(str(h)), 10) for h in header]
    print("  ".join(h.rjust(w) for h, w in zip(header, widths)))
    for line in lines:
        print("  ".join((f"{v:.4g}" if isinstance(v, float) else str(v)).rjust(w) for v, w in zip(line, widths)))
    print(f"{len(t['run'])} runs in {len(lines)} cells; overall success rate {success.mean():.2f}")


if __name__ == "__main__":
    main()
