"""``python -m telasto_jobs worker ...`` is ``telasto worker ...`` (the embedded server's worker).

The command is the installation's ``telasto`` console script, looked up by name: the queue layer imports no
telasto module, and ``telasto worker`` injects the simulation runner.
"""

from __future__ import annotations

import sys
from importlib.metadata import entry_points


def run() -> int:
    commands = entry_points(group="console_scripts", name="telasto")
    if not commands:
        print("python -m telasto_jobs: the `telasto` command is not installed (pip install telasto)", file=sys.stderr)
        return 2
    main = next(iter(commands)).load()
    return int(main(sys.argv[1:]))


if __name__ == "__main__":
    raise SystemExit(run())
