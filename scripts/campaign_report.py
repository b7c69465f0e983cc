#!/usr/bin/python3
"""Campaign report: DIR/report/index.html (static, no JavaScript) and its PNG plots from a campaign
folder's runs.csv, solves.csv and summary.json (docs/campaign_report.md).
usage: /usr/bin/python3 scripts/campaign_report.py DIR | --help | --version
exit 0 report written, 2 missing or malformed input (file:line:col: key: reason on stderr)."""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from report.errors import InputError  # noqa: E402


def main(argv):
    if len(argv) == 2 and argv[1] in ("-h", "--help"):
        print(__doc__)
        return 0
    if len(argv) == 2 and argv[1] == "--version":
        from fsvf_version import version_line
        print(version_line("campaign_report.py"))
        return 0
    if len(argv) != 2 or argv[1].startswith("-"):
        print("usage: campaign_report.py DIR (see --help)", file=sys.stderr)
        return 2
    folder = argv[1]
    from report import load
    try:
        summary, runs, dispersed, solves = load.read_campaign(folder)
    except InputError as e:
        print(f"campaign_report: {e}", file=sys.stderr)
        return 2
    from report import page  # matplotlib: only once the inputs are known good (fast exit 2)
    path = page.build(folder, summary, runs, dispersed, solves)
    print(f"campaign_report: {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
