"""Helpers of scripts/campaign_report.py: strict readers (positions in every error), formatting,
statistics, plots and the HTML page. Debian's /usr/bin/python3 with matplotlib + numpy only."""
