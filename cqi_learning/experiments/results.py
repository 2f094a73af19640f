"""Results files: a flat CSV per experiment plus a JSON with everything (curves, metadata)."""
from __future__ import annotations

import csv
import io
import json
import os
import sys
import time

from taig_core import atomic_write_text

from ..training import versions


def _flat(row: dict) -> dict:
    out = {}
    for k, v in row.items():
        if k in ("curve", "policy") or isinstance(v, dict):
            continue
        out[k] = json.dumps(v) if isinstance(v, (list, tuple)) else v
    return out


def write_csv(path: str, rows: list[dict]) -> str:
    """Write ``rows`` (dicts) as CSV with the union of their keys as columns."""
    flat = [_flat(r) for r in rows]
    cols: list[str] = []
    for r in flat:
        for k in r:
            if k not in cols:
                cols.append(k)
    text = io.StringIO(newline="")
    w = csv.DictWriter(text, fieldnames=cols)
    w.writeheader()
    w.writerows(flat)
    atomic_write_text(path, text.getvalue())
    return path


def write_json(path: str, data) -> str:
    atomic_write_text(path, json.dumps(data, indent=1, default=_json_default) + "\n")
    return path


def _json_default(obj):
    if hasattr(obj, "to_dict"):
        return obj.to_dict()
    if hasattr(obj, "tolist"):
        return obj.tolist()
    if hasattr(obj, "item"):
        return obj.item()
    raise TypeError(f"cannot serialise {type(obj).__name__}")


def run_metadata(meta: dict) -> dict:
    """Metadata common to every results file: command line, time, versions."""
    return {**meta, "argv": sys.argv, "created": time.strftime("%Y-%m-%dT%H:%M:%S%z"),
            "versions": versions()}


def write_rows(out_dir: str, stem: str, rows: list[dict], meta: dict, extra: dict | None = None,
               curves: bool = True) -> list[str]:
    """``<stem>.csv`` (one row per trial) and ``<stem>.json`` (rows with metadata, and with the
    training curves unless ``curves=False``)."""
    os.makedirs(out_dir, exist_ok=True)
    csv_path = write_csv(os.path.join(out_dir, f"{stem}.csv"), rows)
    drop = {"policy"} if curves else {"policy", "curve"}
    payload = {"meta": run_metadata(meta), **(extra or {}),
               "rows": [{k: v for k, v in r.items() if k not in drop} for r in rows]}
    json_path = write_json(os.path.join(out_dir, f"{stem}.json"), payload)
    return [csv_path, json_path]
