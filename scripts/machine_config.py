"""Writes a machine experiment config from config/experiments/machine_sensor.yaml with some keys
of its `machine:` section changed; paths are made absolute so the file works from anywhere.

usage: /usr/bin/python3 scripts/machine_config.py OUT.yaml key=value ...   (e.g. media="RS 11 G")
A value is read as YAML (numbers stay numbers); `workpieces=[]` drops the workpieces.
"""
import pathlib
import sys

import yaml

TEMPLATE = pathlib.Path(__file__).resolve().parent.parent / "config/experiments/machine_sensor.yaml"


def write_machine_config(path, dem_overrides=None, **changes):
    """`changes` go into the `machine:` section, `dem_overrides` (a dict) into `dem_overrides:`."""
    cfg = yaml.safe_load(TEMPLATE.read_text())
    cfg.setdefault("dem_overrides", {}).update(dem_overrides or {})
    for key in ("materials", "dem"):
        cfg[key] = str((TEMPLATE.parent / cfg[key]).resolve())
    m = cfg["machine"]
    for key in ("machine", "meshes_dir", "media_file", "workpieces_file", "fill_cache"):
        m[key] = str((TEMPLATE.parent / m[key]).resolve())
    m.update(changes)
    if not m.get("workpieces"):
        m.pop("workpieces", None)
    path = pathlib.Path(path)
    path.write_text(yaml.safe_dump(cfg, sort_keys=False))
    return path


if __name__ == "__main__":
    if len(sys.argv) >= 2 and sys.argv[1] in ("-h", "--help"):
        print(__doc__)
        sys.exit(0)
    # An output path that looks like an option is a mistyped flag, not a file to write.
    if len(sys.argv) < 2 or sys.argv[1].startswith("-"):
        sys.exit(__doc__)
    bad = [a for a in sys.argv[2:] if "=" not in a]
    if bad:
        sys.exit(f"machine_config.py: expected key=value, got {bad[0]!r}\n{__doc__}")
    pairs = (a.split("=", 1) for a in sys.argv[2:])
    write_machine_config(sys.argv[1], **{k: yaml.safe_load(v) for k, v in pairs})
