"""--version of the project's Python scripts: "NAME VERSION (REVISION)", as the executables print it."""
import os
import re
import subprocess


def version_line(name):
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    version = "unknown"
    try:
        with open(os.path.join(root, "CMakeLists.txt"), encoding="utf-8") as f:
            m = re.search(r"^project\(\w+ VERSION ([0-9.]+)", f.read(), re.M)
            version = m.group(1) if m else version
    except OSError:
        pass
    try:
        rev = subprocess.run(["git", "-C", root, "rev-parse", "--short", "HEAD"], capture_output=True,
                             text=True, check=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", root, "diff", "--quiet", "HEAD", "--"]).returncode != 0
        rev += "-dirty" if dirty else ""
    except (OSError, subprocess.CalledProcessError):
        rev = "unknown"
    return f"{name} {version} ({rev})"
