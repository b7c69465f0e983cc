"""One error type for bad input: 'file:line:col: key: reason' (exit code 2 in campaign_report.py)."""


class InputError(Exception):
    def __init__(self, path, line, col, key, reason):
        self.path, self.line, self.col, self.key, self.reason = path, line, col, key, reason
        where = path if line is None else f"{path}:{line}:{col if col is not None else 1}"
        super().__init__(f"{where}: {key}: {reason}" if key else f"{where}: {reason}")
