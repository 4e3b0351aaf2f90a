"""The runs of a sweep: the Cartesian product of the variable values, each with its folder
name, and the manifest that ties a sweep folder to one script text."""
from __future__ import annotations

import hashlib
import itertools
import json
import re
import shutil
from dataclasses import dataclass
from pathlib import Path

from ...core.errors import InputError
from ...io.atomic import atomic_write

MANIFEST = "manifest.json"
_UNSAFE = re.compile(r"[^A-Za-z0-9._+-]")


@dataclass(frozen=True)
class Case:
    """One run: its folder name under ``runs/`` and its variable values (name → text)."""
    name: str
    values: tuple[tuple[str, str], ...]

    @property
    def variables(self) -> dict[str, str]:
        return dict(self.values)


def case_name(values: dict[str, str]) -> str:
    # the values are the folder name, so a result can be found from the table by eye;
    # characters a file system might refuse become '~'
    return "_".join(f"{n}={_UNSAFE.sub('~', v)}" for n, v in values.items())


def cartesian(grid: dict[str, list[str]]) -> list[Case]:
    names = list(grid)
    cases, seen = [], set()
    for combo in itertools.product(*(grid[n] for n in names)):
        values = dict(zip(names, combo))
        name = base = case_name(values)
        k = 2
        while name in seen:          # two values that only differ in unsafe characters
            name, k = f"{base}~{k}", k + 1
        seen.add(name)
        cases.append(Case(name, tuple(values.items())))
    return cases


def script_hash(path: Path) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def check_manifest(out: Path, manifest: dict, fresh: bool) -> None:
    """Write ``out/manifest.json``; a folder made for another script text is refused (its
    results would be mixed with the new ones) unless ``fresh``, which clears it first."""
    path = out / MANIFEST
    if path.exists():
        try:
            old = json.loads(path.read_text())
        except (OSError, ValueError):
            old = {}
        if old.get("script_sha256") != manifest["script_sha256"]:
            if not fresh:
                raise InputError(
                    f"the sweep folder '{out}' holds runs of another version of the script "
                    f"('{old.get('script', '?')}' changed since): its results would be mixed "
                    "with the new ones; give --fresh to discard them or another --out",
                    token=str(out))
        if fresh:
            shutil.rmtree(out / "runs", ignore_errors=True)
    elif fresh:
        shutil.rmtree(out / "runs", ignore_errors=True)
    atomic_write(str(path), (json.dumps(manifest, indent=1) + "\n").encode())
