"""The README's hand-run examples run as written.

Every ``sphablate`` command in the bash blocks of the README section "Run one scene by hand" (up to the next
section) runs in a scratch folder, after the block's own ``sphablate scene --defaults > scene.yaml``: it must exit 0
without a traceback, the pulse-train example must not warn about its own box, and the shielding example must report
the onset it promises. The workflow commands of the other blocks are exercised by CI itself (.ci/run).
"""

import re
import subprocess
from pathlib import Path

import pytest

README = Path(__file__).resolve().parents[1] / "README.md"
SECTION = "## Run one scene by hand"


def _commands() -> list[str]:
    text = README.read_text(encoding="utf-8")
    start = text.index(SECTION)
    end = text.index("\n## ", start + len(SECTION))
    blocks = re.findall(r"```bash\n(.*?)```", text[start:end], flags=re.S)
    commands = []
    for block in blocks:
        joined = re.sub(r"\\\n\s*", " ", block)
        for line in joined.splitlines():
            line = line.split("  #")[0].strip()
            if line.startswith("sphablate "):
                commands.append(line)
    return commands


COMMANDS = _commands()


def test_the_section_holds_the_examples():
    assert COMMANDS[0].startswith("sphablate scene --defaults > scene.yaml")
    assert len(COMMANDS) >= 7, COMMANDS


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    path = tmp_path_factory.mktemp("readme")
    subprocess.run(COMMANDS[0], shell=True, cwd=path, check=True, timeout=120)
    return path


@pytest.mark.parametrize("command", COMMANDS[1:])
def test_each_example_runs_as_written(folder, command):
    out = subprocess.run(command, shell=True, cwd=folder, capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stderr[-3000:]
    assert "Traceback" not in out.stderr
    if "laser.pulses" in command:
        assert "warning" not in out.stderr, out.stderr
    if "plume_shielding=true" in command:
        assert re.search(r"plume shielding: began at [0-9.]+ ns", out.stderr), out.stderr
