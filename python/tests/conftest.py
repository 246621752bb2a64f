import os
import pathlib
import shutil

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
FAUST = ROOT / "fixtures" / "tiny" / "faust"


@pytest.fixture(scope="session")
def pair():
    import adjmap

    return adjmap.read_mesh(FAUST / "tr_reg_003.off"), adjmap.read_mesh(FAUST / "tr_reg_017.off")


@pytest.fixture(scope="session")
def adjmap_bin():
    """The `adjmap` CLI: $ADJMAP_BIN (CI sets it: then it must exist), else a
    build under target/, else the test is skipped."""
    env = os.environ.get("ADJMAP_BIN")
    if env:
        assert pathlib.Path(env).is_file(), f"ADJMAP_BIN={env} does not exist"
        return env
    for p in (ROOT / "target" / "release" / "adjmap", ROOT / "target" / "debug" / "adjmap"):
        if p.is_file():
            return str(p)
    found = shutil.which("adjmap")
    if found:
        return found
    pytest.skip("no adjmap binary (set ADJMAP_BIN or cargo build -p adjmap-cli)")
