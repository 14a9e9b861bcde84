"""The default tables, found as the `boomtab` tool finds them."""

import os
from pathlib import Path

_HERE = Path(__file__).resolve().parent


def data_dir():
    """The data directory of the default tables, the first of
      1. $BOOMTAB_DATA, when set and not empty (it must be a directory);
      2. PREFIX/share/boomtab for this package in PREFIX/lib/python3*/*-packages
         (make install, the .deb, pip installs under a PREFIX);
      3. the source tree's tables/ (package in python/ or build/python/).
    Raises FileNotFoundError naming every place looked at."""
    env = os.environ.get("BOOMTAB_DATA")
    if env:
        if not os.path.isdir(env):
            raise FileNotFoundError(f"BOOMTAB_DATA={env}: not a directory (it names the "
                                    "directory of the default tables)")
        return env
    looked = []
    up = _HERE.parents
    for n, sub in ((3, ("share", "boomtab")), (2, ("tables",)), (1, ("tables",))):
        if n >= len(up):
            continue
        d = up[n].joinpath(*sub)
        if d.is_dir():
            return str(d)
        looked.append(str(d))
    raise FileNotFoundError("boomtab: no data directory of default tables; looked at "
                            "BOOMTAB_DATA (not set), " + ", ".join(looked))


def default_table_paths():
    """Every table file (*.btab) of the data directory, sorted by name."""
    return sorted(str(p) for p in Path(data_dir()).glob("*.btab"))
