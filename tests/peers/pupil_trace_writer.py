"""Writes recorded gaze traces the way other programs do: with Python's csv and json
modules, into the directory given as the first argument.

Sample i: time_s = i / 200, x_px = 100 + i / 4, y_px = 50 + i / 2, confidence = (i % 10) / 10.
Sample 7 is broken in both files: an empty confidence in the CSV, a NaN in the JSON lines
(Python writes the non-standard literal `NaN`).
"""

import csv
import json
import os
import sys

SAMPLES = 40
BROKEN = 7


def sample(i):
    return {
        "time_s": i / 200,
        "x_px": 100 + i / 4,
        "y_px": 50 + i / 2,
        "confidence": (i % 10) / 10,
        "eye": "binocular",
    }


def main(directory):
    with open(os.path.join(directory, "trace.csv"), "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=["eye", "time_s", "x_px", "y_px", "confidence"])
        writer.writeheader()
        for i in range(SAMPLES):
            row = sample(i)
            if i == BROKEN:
                row["confidence"] = ""
            writer.writerow(row)
    with open(os.path.join(directory, "trace.jsonl"), "w") as f:
        for i in range(SAMPLES):
            row = sample(i)
            if i == BROKEN:
                row["confidence"] = float("nan")
            f.write(json.dumps(row) + "\n")


if __name__ == "__main__":
    main(sys.argv[1])
