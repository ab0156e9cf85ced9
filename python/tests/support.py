"""What the tests share: the repository's samples and the installed `skyaero` command."""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path
from typing import Any, Dict, List

ROOT = Path(__file__).resolve().parents[2]
SAMPLES = ROOT / "samples"
MANUAL = SAMPLES / "manual-single-stage.xlsx"
MANUAL_WIND = SAMPLES / "manual-wind.xlsx"
UNCERTAINTIES = SAMPLES / "manual-uncertainties.toml"


def every_sample() -> List[Path]:
    """Every workbook of the samples, the validation set's too."""
    return sorted(SAMPLES.glob("*.xlsx")) + sorted((SAMPLES / "validation").glob("*.xlsx"))


def skyaero_command() -> str:
    """The `skyaero` command the package installed beside this interpreter."""
    here = Path(sys.executable).parent / ("skyaero.exe" if os.name == "nt" else "skyaero")
    found = str(here) if here.exists() else shutil.which("skyaero")
    assert found, "the skyaero command is not installed beside the interpreter"
    return found


def cli(*args: Any, check: bool = True) -> subprocess.CompletedProcess:
    done = subprocess.run(
        [skyaero_command(), *map(str, args)], capture_output=True, text=True, timeout=600
    )
    if check:
        assert done.returncode == 0, done.stderr
    return done


def cli_json(*args: Any) -> Dict[str, Any]:
    return json.loads(cli(*args).stdout)


def with_cell(src: Path, dst: Path, cell: str, xml: str) -> None:
    """A copy of workbook `src` whose Input-sheet cell `cell` is replaced by the XML `xml`."""
    with zipfile.ZipFile(src) as zin, zipfile.ZipFile(dst, "w", zipfile.ZIP_DEFLATED) as zout:
        book = zin.read("xl/workbook.xml").decode()
        rels = zin.read("xl/_rels/workbook.xml.rels").decode()
        rid = re.search(r'<sheet[^>]*name="Input"[^>]*r:id="([^"]+)"', book).group(1)
        target = re.search(rf'Id="{rid}"[^>]*Target="([^"]+)"', rels) or re.search(
            rf'Target="([^"]+)"[^>]*Id="{rid}"', rels
        )
        sheet = "xl/" + target.group(1).lstrip("/").removeprefix("xl/")
        for item in zin.infolist():
            data = zin.read(item.filename)
            if item.filename == sheet:
                text = data.decode()
                pattern = rf'<c r="{cell}"[^>]*?(?:/>|>.*?</c>)'
                assert re.search(pattern, text), f"no cell {cell} in {sheet}"
                text = re.sub(pattern, xml, text, count=1)
                data = text.encode()
            zout.writestr(item, data)
